"""navfw's conformance kit: check that a plugin does what navfw relies on.

    from navfw.testing import check_plugin
    check_plugin(MyPlanner)            # raises ConformanceError listing every failed check

`plugin_params("my-dist")` parametrizes a pytest test over a distribution's entry points;
`navfw check KIND NAME` runs the same checks from the command line.
"""

from navfw.testing.check import check_plugin, run_checks
from navfw.testing.options import CheckOptions
from navfw.testing.pytest_helpers import plugin_params
from navfw.testing.report import CheckOutcome, ConformanceError, Report
from navfw.testing.worlds import KitWorld

__all__ = ["CheckOptions", "CheckOutcome", "ConformanceError", "KitWorld", "Report", "check_plugin",
           "plugin_params", "run_checks"]
