"""Path smoothing: the checks every smoothed path passes (apply.py) and the path operations the
built-in smoother plugins share (checks.py: motion checks for a footprint, curve connections)."""
