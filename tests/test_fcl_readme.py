"""The README's FCL section: its scene-file example loads and its Python example runs."""

from __future__ import annotations

import re
from pathlib import Path


ROOT = Path(__file__).resolve().parents[1]
SECTION = "## Continuous-collision worlds (FCL) and scene files\n"


def _blocks(language: str) -> list[str]:
    body = (ROOT / "README.md").read_text().split(SECTION, 1)[1].split("\n## ", 1)[0]
    return re.findall(rf"```{language}\n(.*?)```", body, flags=re.S)


def test_scene_format_example_loads(tmp_path):
    from navfw.worlds.scene import load_scene

    (example,) = _blocks("toml")
    path = tmp_path / "example.toml"
    path.write_text(example)
    scene = load_scene(path)
    assert [s.kind for s in scene.obstacles] == ["circle", "box", "polygon"]
    assert len(scene.terrain) == 1 and scene.terrain[0].cost == 4.0
    assert scene.resolution == 0.1 and scene.name == "door"


def test_python_example_runs_and_matches_its_comment(monkeypatch):
    monkeypatch.chdir(ROOT)
    (example,) = _blocks("python")
    ns: dict = {}
    exec(compile(example, "README fcl", "exec"), ns)
    contact = ns["world"].motion_contact((1, 1), (9, 7), radius=0.15)
    assert abs(contact.t - 0.4625) < 1e-9 and contact.obstacle.startswith("wall south")
    assert ns["grid"].cost is not None
