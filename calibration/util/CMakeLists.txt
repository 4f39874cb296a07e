bpmcal_layer(bpm_util DEPS tomlplusplus::tomlplusplus OpenSSL::Crypto nlohmann_json::nlohmann_json)
