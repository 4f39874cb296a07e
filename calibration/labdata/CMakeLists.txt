bpmcal_layer(bpm_labdata DEPS bpm_util bpm_engine bpmcal_hdf5)
