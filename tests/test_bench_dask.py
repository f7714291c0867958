"""The Dask executor on a local cluster gives the same records as the local executor."""

from __future__ import annotations

import logging

import pytest

from navfw.bench import config, execute, executors, record, store
from navfw.bench.driver import run_benchmark



@pytest.mark.slow
def test_dask_local_cluster_gives_the_local_records(tmp_path, monkeypatch):
    exp = config.parse({
        "seeds": 2, "budget": {"planner_time": 1.0, "run_timeout": 20.0},
        "worlds": [{"name": "hw0", "queries": [{"cases": ["coarse-b", "fine-a"]},
                                               {"random": 2, "seed": 4, "min_distance": 2.0}]}],
        "planners": [{"name": "astar"}, {"name": "astar-online"},
                     # PRM on a milestones budget: the same records whatever the executor
                     {"name": "prm", "params": {"milestones": 150, "time_limit": 1e6}}]})
    quiet = open("/dev/null", "w")
    local = run_benchmark(exp, tmp_path / "local", jobs=2, write_plots=False, progress_stream=quiet)
    closed = []
    real_close = executors.DaskExecutor.close

    def spy_close(self):
        had = self.cluster is not None
        real_close(self)
        closed.append(had and self.cluster is None)

    monkeypatch.setattr(executors.DaskExecutor, "close", spy_close)
    seen = _Records()
    logging.getLogger("distributed").addHandler(seen)
    try:
        dask = run_benchmark(exp, tmp_path / "dask", jobs=2, executor="dask", write_plots=False,
                             progress_stream=quiet)
    finally:
        logging.getLogger("distributed").removeHandler(seen)
    # Dask's INFO chatter (worker registration, a 'cancel' line per finished run...) stays
    # hidden at the default log level, so that the progress lines stay readable.
    chatter = [r.getMessage() for r in seen.records if r.levelno < logging.WARNING]
    assert not chatter, chatter[:5]
    assert closed and closed[0], "the LocalCluster was not shut down"
    a = {r["id"]: record.comparable(r) for r in store.read_runs(tmp_path / "local")}
    b = {r["id"]: record.comparable(r) for r in store.read_runs(tmp_path / "dask")}
    assert len(a) == len(b) == 4 * 3 * 2
    assert a == b
    assert dask.ran == local.ran == 24
    assert {r["stopped_by"] for r in a.values() if r["planner"] == "prm"} == {"milestones"}


class _Records(logging.Handler):
    """Keeps every record that gets past the logger's level."""

    def __init__(self) -> None:
        super().__init__(logging.DEBUG)
        self.records: list[logging.LogRecord] = []

    def emit(self, record: logging.LogRecord) -> None:
        self.records.append(record)
