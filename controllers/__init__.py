"""navfw's built-in controllers. Each is registered in pyproject.toml under `navfw.controllers`."""
