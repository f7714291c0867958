"""navfw's built-in worlds. Each is registered in pyproject.toml under `navfw.worlds`."""
