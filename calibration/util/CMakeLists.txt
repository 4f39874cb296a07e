bpmcal_layer(bpm_util DEPS tomlplusplus::tomlplusplus OpenSSL::Crypto)
