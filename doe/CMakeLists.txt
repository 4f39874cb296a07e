# doe/ depends on Eigen and the header-only nlohmann-json only: it must stay usable outside bpmcal.
bpmcal_layer(bpm_doe DEPS Eigen3::Eigen nlohmann_json::nlohmann_json)
