bpmcal_layer(bpm_scene DEPS bpm_library bpm_engine)
