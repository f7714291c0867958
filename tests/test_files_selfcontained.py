"""A run's result carries what its pictures need: a saved result.json redraws with the same
code as the live run, without its world plugin, and gives the same picture."""

from __future__ import annotations

import json

import numpy as np
import pytest

import navfw
from navfw import errors
from navfw.runner import PluginChoice, RunConfig, run
from navfw.viz.plotting import plot_result, plot_view
from navfw.viz.view import view_of


def _pixels(path):
    import matplotlib.image

    return matplotlib.image.imread(path)


@pytest.mark.parametrize("planner, params", [("astar", {}), ("rrtstar", {"iterations": "300"})])
def test_a_saved_result_redraws_alone_and_like_the_live_run(tmp_path, monkeypatch, planner, params):
    result = run(RunConfig(planner=PluginChoice(planner, params), controller=PluginChoice("p"),
                           case="fine-a", seed=2))
    assert result.status == "reached", result.message
    live = plot_result(result, tmp_path / "live.png")
    saved = result.save(tmp_path / "result.json")
    data = json.loads(saved.read_text())
    assert data["schema_version"] == 2 and data["footprint"] == "disc:0"
    assert data["world_drawing"]["grid"]["resolution"] == 0.1
    view_live = view_of(result.to_dict())
    # Redrawing from the file must not need the world plugin (nor any other plugin).
    def no_plugins(*args, **kwargs):
        raise AssertionError("a saved result.json redraws without loading plugins")
    monkeypatch.setattr(navfw.registry, "load", no_plugins)
    monkeypatch.setattr(navfw.registry, "create", no_plugins)
    view = view_of(data, "result.json")
    assert len(view.tree_edges) == len(view_live.tree_edges) == len(result.plan.drawing.edges)
    assert len(view.expanded) == len(result.plan.drawing.expanded)
    assert (planner == "rrtstar") == (len(view.tree_edges) > 0)
    redrawn = plot_view(view, tmp_path / "saved.png")
    a, b = _pixels(live), _pixels(redrawn)
    assert a.shape == b.shape and np.abs(a - b).max() < 1e-6


def test_a_schema_1_result_still_redraws_from_its_inputs(tmp_path):
    result = run(RunConfig(case="fine-b"))
    data = result.to_dict()
    data["schema_version"] = 1
    for key in ("world_drawing", "footprint"):
        del data[key]
    view = view_of(data)
    assert view.world.grid.resolution == 0.1 and len(view.plan_path) == len(result.plan.path)


def test_a_malformed_world_drawing_is_bad_input():
    data = run(RunConfig(case="fine-b")).to_dict()
    data["world_drawing"]["grid"]["blocked"] = {"dtype": "object", "shape": [1], "zlib_base64": ""}
    with pytest.raises(errors.BadInput, match="world_drawing"):
        view_of(data, "r.json")
