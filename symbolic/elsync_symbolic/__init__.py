"""elsync's symbolic side: the paper's model in CasADi, its verification, the Rust emitter."""
