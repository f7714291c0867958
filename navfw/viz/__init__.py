"""Pictures of runs and benchmarks: static plots (`plotting`) and animations (`animation`)."""
