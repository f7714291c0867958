"""Estimator plugins beyond the built-in `truth` (which stays in navfw.estimators)."""
