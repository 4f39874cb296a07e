# doe/ depends on Eigen only: it must stay usable outside bpmcal.
bpmcal_layer(bpm_doe DEPS Eigen3::Eigen)
