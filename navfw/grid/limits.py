"""The grid size limits' navfw 0.2 home: they live in navfw.limits (a lower layer: the plugin
interfaces and map readers check sizes without importing the grid search package)."""

from navfw.limits import (DEFAULT_MAX_CELLS, check_cells, check_movingai_header,  # noqa: F401
                          check_resolution)
