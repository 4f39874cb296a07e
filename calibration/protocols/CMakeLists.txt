bpmcal_layer(bpm_protocols DEPS bpm_labdata bpm_engine bpmcal_hdf5 OpenMP::OpenMP_CXX Threads::Threads)
