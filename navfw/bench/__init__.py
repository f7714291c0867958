"""navfw bench: reproducible, isolated, resumable planner benchmarks (TOML experiments).

config  -> the experiment, validated; queries -> the (start, goal) pairs; execute -> isolated
bounded runs on a local or Dask executor; store -> runs.jsonl; report -> tables and plots;
ompl_log -> OMPL's benchmark log format.
"""
