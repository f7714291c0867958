"""navfw's built-in robots. Each is registered in pyproject.toml under `navfw.robots`."""
