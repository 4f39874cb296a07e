bpmcal_layer(bpm_reports DEPS bpm_calibration)
