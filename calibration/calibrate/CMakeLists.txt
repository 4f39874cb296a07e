bpmcal_layer(bpm_calibrate
  DEPS bpm_library bpm_design_io bpm_doe NLopt::nlopt_cxx Ceres::ceres SQLite::SQLite3 MPI::MPI_C
       OpenMP::OpenMP_CXX Threads::Threads)
