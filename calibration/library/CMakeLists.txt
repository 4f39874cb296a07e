bpmcal_layer(bpm_library DEPS bpm_protocols)
