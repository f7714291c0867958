"""docs/worlds.md's FCL section: its scene-file example loads and its Python example runs as claimed."""

from __future__ import annotations

from tests.doc_examples import ROOT, blocks, run_page

PAGE = ROOT / "docs/worlds.md"


def test_scene_format_example_loads(tmp_path):
    from navfw.scene.scenefile import load_scene

    (example,) = blocks(PAGE, section="Scene files", language="toml")
    path = tmp_path / "example.toml"
    path.write_text(example.code)
    scene = load_scene(path)
    assert [s.kind for s in scene.obstacles] == ["circle", "box", "polygon"]
    assert len(scene.terrain) == 1 and scene.terrain[0].cost == 4.0
    assert scene.resolution == 0.1 and scene.name == "door"


def test_python_example_runs_and_matches_its_comment(tmp_path, monkeypatch):
    ns = run_page(PAGE, tmp_path, monkeypatch)
    (example,) = blocks(PAGE, section="Scene files", language="python")
    assert "Contact(t=0.4625, obstacle='wall south" in example.code
    contact = ns["world"].motion_contact((1, 1), (9, 7), radius=0.15)
    assert abs(contact.t - 0.4625) < 1e-9 and contact.obstacle.startswith("wall south")
    assert ns["grid"].cost is not None
