"""navfw's built-in path smoothers. Each is registered in pyproject.toml under `navfw.smoothers`."""
