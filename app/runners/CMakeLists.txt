bpmcal_layer(bpm_app DEPS bpm_calibrate bpm_scene bpm_reports bpm_design_io)
