"""navfw's built-in estimators (`truth`, `particle-filter`), installed as `navfw.estimators`."""
