"""Ctrl-C during the PRM family exits 130 at once, and every accepted seed is its own OMPL run."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import pytest

pytest.importorskip("ompl")

from navfw import errors  # noqa: E402
from navfw.ompl.seeding import MAX_SEED, ompl_seed_of  # noqa: E402
from tests.cli_helpers import INTERRUPTED, interrupt_while_planning, navfw as run_cli  # noqa: E402


def test_seeds_map_one_to_one_and_out_of_range_seeds_are_refused():
    assert ompl_seed_of(0) == 1 and ompl_seed_of(1) == 2
    assert ompl_seed_of(MAX_SEED) == 2**32 - 1          # OMPL's largest seed
    for bad in (MAX_SEED + 1, 2**32, -1):
        with pytest.raises(errors.BadInput):
            ompl_seed_of(bad)


@pytest.mark.slow
def test_seed_1_and_2_to_the_32_are_not_the_same_run(tmp_path):
    out1 = tmp_path / "one"
    r = run_cli("run", "--world", "hw0", "--planner", "rrtconnect", "--set", "planner.iterations=300",
                "--seed", "1", "--out", str(out1))
    assert r.returncode == 0, r.stderr
    assert json.loads((out1 / "result.json").read_text())["plan"]["stats"]["ompl_seed"] == 2
    big = tmp_path / "big"
    r = run_cli("run", "--world", "hw0", "--planner", "rrtconnect", "--set", "planner.iterations=300",
                "--seed", str(2**32), "--out", str(big))
    assert r.returncode == 2
    assert len(r.stderr.strip().splitlines()) == 1 and "4294967294" in r.stderr
    assert not (big / "result.json").exists() and not (big / "plot.png").exists()


@pytest.mark.parametrize("name", ["prm", pytest.param("prm", marks=pytest.mark.slow),
                                  pytest.param("prmstar", marks=pytest.mark.slow)])
def test_ctrl_c_during_prm_exits_130_promptly(name, tmp_path):
    env = {**os.environ, "MPLBACKEND": "Agg"}
    proc = subprocess.Popen([sys.executable, "-m", "navfw.cli", "run", "--world", "hw0",
                             "--planner", name, "--set", "planner.time_limit=20", "--set", "planner.iterations=none", "-v",
                             "--out", str(tmp_path / "o")],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)
    code, err, waited = interrupt_while_planning(proc)    # once the roadmap is growing
    assert code in INTERRUPTED, err[-300:]
    assert "terminate called" not in err
    # measured 0.13-0.3 s quiet, 1.8 s at load 10 on 2 cores; a hang would run to the 20 s limit
    assert waited < 5.0, f"took {waited:.2f} s to stop"
