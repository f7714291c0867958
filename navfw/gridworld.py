"""Deprecated 0.1 import path: the grid-world base now lives in `navfw.grid.world`."""

import warnings

from navfw.grid.world import *  # noqa: F401,F403
from navfw.grid.world import GridWorld  # noqa: F401

warnings.warn("navfw.gridworld is deprecated; import from navfw.grid.world",
              DeprecationWarning, stacklevel=2)
