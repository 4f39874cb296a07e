# Benchmarks over the engine (`bpmcal bench`): kept out of the engine library itself.
bpmcal_layer(bpm_bench DEPS bpm_engine)
