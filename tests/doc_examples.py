"""Find and run the code examples of README.md and docs/*.md, so the documentation stays true.

A fenced code block whose preceding line is `<!-- runnable -->` (invisible on GitHub and on the
site) is an example that must run as written: `python` blocks are executed in order in one
namespace per page, `bash` blocks with `bash -euo pipefail`, each in a temporary directory that
holds a copy of the repository's `examples/` folder (examples refer to files there). `navfw` on
a bash block's PATH is the navfw of the interpreter running the tests.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
import types
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
MARKER = "<!-- runnable -->"
_FENCE = re.compile(r"^```(\w*)[^\n]*\n(.*?)^```[ \t]*$", re.M | re.S)


@dataclass(frozen=True)
class Block:
    """One fenced code block of a Markdown file."""

    path: Path
    line: int
    language: str
    code: str
    runnable: bool

    @property
    def where(self) -> str:
        return f"{self.path.relative_to(ROOT)}:{self.line}"


def doc_files() -> list[Path]:
    """README.md and every Markdown page of the documentation site."""
    return [ROOT / "README.md"] + sorted(p for p in (ROOT / "docs").rglob("*.md")
                                         if "_hooks" not in p.parts)


def blocks(path: Path, section: str | None = None, language: str | None = None) -> list[Block]:
    """The fenced code blocks of `path` (only under the heading `section`, of `language`)."""
    text = path.read_text()
    start, end = 0, len(text)
    if section is not None:
        heading = re.search(rf"^(#+) {re.escape(section)}[ \t]*$", text, re.M)
        if heading is None:
            raise LookupError(f"{path.relative_to(ROOT)} has no heading {section!r}")
        start = heading.end()
        depth = len(heading.group(1))
        following = re.compile(rf"^#{{1,{depth}}} ", re.M).search(text, start)
        end = following.start() if following else len(text)
    found = []
    for m in _FENCE.finditer(text, start, end):
        before = text[:m.start()].rstrip("\n").rsplit("\n", 1)[-1].strip()
        found.append(Block(path, text.count("\n", 0, m.start()) + 1, m.group(1), m.group(2),
                           before == MARKER))
    return [b for b in found if language is None or b.language == language]


def runnable_blocks(path: Path) -> list[Block]:
    """The blocks of `path` marked `<!-- runnable -->`."""
    return [b for b in blocks(path) if b.runnable]


def workspace(tmp: Path) -> Path:
    """A scratch directory with a copy of examples/, as the examples expect."""
    shutil.copytree(ROOT / "examples", tmp / "examples")
    return tmp


def run_page(path: Path, tmp: Path, monkeypatch) -> dict:
    """Run every runnable block of `path` in `tmp`; returns the Python namespace they built."""
    runnable = runnable_blocks(path)
    assert runnable, f"{path.relative_to(ROOT)} has no block marked {MARKER}"
    workspace(tmp)
    monkeypatch.chdir(tmp)
    module = types.ModuleType("doc_example_" + re.sub(r"\W", "_", path.stem))
    monkeypatch.setitem(sys.modules, module.__name__, module)   # dataclasses look classes up there
    namespace = module.__dict__
    for block in runnable:
        if block.language == "python":
            exec(compile(block.code, block.where, "exec"), namespace)
        elif block.language in ("bash", "sh"):
            run_shell(block, tmp)
        else:
            raise AssertionError(f"{block.where}: cannot run a {block.language!r} block")
    return namespace


def run_shell(block: Block, cwd: Path, timeout: float = 600) -> None:
    """Run a bash block; every command must succeed."""
    bin_dir = cwd / ".doc-bin"
    bin_dir.mkdir(exist_ok=True)
    shim = bin_dir / "navfw"
    shim.write_text(f'#!/bin/sh\nexec "{sys.executable}" -m navfw.cli "$@"\n')
    shim.chmod(0o755)
    env = {**os.environ, "MPLBACKEND": "Agg",
           "PATH": os.pathsep.join([str(bin_dir), str(Path(sys.executable).parent),
                                    os.environ.get("PATH", "")])}
    done = subprocess.run(["bash", "-euo", "pipefail", "-c", block.code], cwd=cwd, env=env,
                          capture_output=True, text=True, timeout=timeout)
    assert done.returncode == 0, (
        f"{block.where}: exit {done.returncode}\n--- stdout\n{done.stdout[-3000:]}\n"
        f"--- stderr\n{done.stderr[-3000:]}")
