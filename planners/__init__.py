"""navfw's built-in planners. Each is registered in pyproject.toml under `navfw.planners`."""
