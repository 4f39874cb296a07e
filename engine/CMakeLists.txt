bpmcal_layer(bpm_engine DEPS Eigen3::Eigen bpmcal_hdf5 OpenMP::OpenMP_CXX)
