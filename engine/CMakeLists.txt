bpmcal_layer(bpm_engine DEPS Eigen3::Eigen bpmcal_hdf5 OpenMP::OpenMP_CXX)
# The step's hot loops: -O3 everywhere; -fno-math-errno lets sqrt be a single instruction (it
# changes no result, only drops errno on a negative argument, which validated input never has).
target_compile_options(bpm_engine PRIVATE -O3 -fno-math-errno)
