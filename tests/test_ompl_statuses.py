"""A goal no planner can reach: every sampling planner ends `timeout` (it cannot prove no path),
the grid planners `no_path`; AORRTC's goal-tree approximation is not reported as a broken path."""

from __future__ import annotations

import pytest

from navfw.cli import main



def boxed_goal_map(tmp_path):
    rows = [["."] * 20 for _ in range(20)]
    for i in range(12, 19):
        rows[12][i] = rows[18][i] = rows[i][12] = rows[i][18] = "@"
    path = tmp_path / "box.map"
    path.write_text("type octile\nheight 20\nwidth 20\nmap\n" + "\n".join("".join(r) for r in rows) + "\n")
    return path


@pytest.mark.parametrize("planner,status", [
    ("astar", "no_path"), ("rrtstar", "timeout"), ("aorrtc", "timeout"), ("bitstar", "timeout"),
])
def test_unreachable_goal_statuses(tmp_path, capsys, planner, status):
    code = main(["run", "--world", "movingai", "--set", f"world.file={boxed_goal_map(tmp_path)}",
                 "--start", "1.5,1.5", "--goal", "15.5,15.5", "--planner", planner,
                 "--set", "planner.time_limit=0.15", "--no-save"])
    out = capsys.readouterr().out
    assert code == 1
    first = out.splitlines()[0]
    assert first.startswith(f"status        {status} "), first
    assert "does not begin at the start" not in first
