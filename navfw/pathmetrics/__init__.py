"""Path and run metrics: Bench-MR's formulas, clearance queries, and the one place every
installed metric plugin is computed for a finished run (`compute_metrics`)."""
