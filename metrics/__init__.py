"""navfw's built-in metrics. Each is registered in pyproject.toml under `navfw.metrics`."""
