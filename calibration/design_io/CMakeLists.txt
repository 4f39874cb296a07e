bpmcal_layer(bpm_design_io DEPS bpm_util bpm_doe)
