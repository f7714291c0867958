"""A suite run's DIR/index.html: one self-contained page joining the parts (their bench pages
linked), with every scenario's table equal to suite.json; checked as a file and, where
Chromium and Playwright are installed, in a real headless browser."""

from __future__ import annotations

import json
import re
import pytest

from navfw.bench import suite as suites
from tests.test_bench_html_report import CHROMIUM, Page, chromium_page


def records(part: str, world: str, planners: tuple[str, ...]) -> list[dict]:
    """Bench-like records of two queries x two seeds per planner (one unsolved, one invalid)."""
    out = []
    for q in ("q1", "q2"):
        for k, planner in enumerate(planners):
            for seed in range(2):
                solved = not (k == 1 and q == "q2" and seed == 1)
                out.append({"id": f"{part}-{world}-{q}-{planner}-{seed}", "world": world, "query": q,
                            "planner": planner, "seed": seed, "solved": solved,
                            "valid": (not (k == 0 and seed == 1 and q == "q1")) if solved else None,
                            "time_s": 0.01 * (k + 1) * (seed + 1), "collision_time_s": 0.002 * (k + 1),
                            "path_length": 10.0 + k + seed if solved else None,
                            "min_clearance": 0.3 + 0.1 * k if solved else None,
                            "mean_clearance": 1.0 + 0.1 * k if solved else None,
                            "cusps": float(k) if solved else None,
                            "cost_curve": [[0.01, 12.0 + k], [0.1, 11.0 + k]] if k == 1 and solved else None})
    return out


@pytest.fixture(scope="module")
def suite_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("suite")
    suite = suites.load("trust")
    results = {"car": records("car", "parking-rows", ("hybrid-astar", "rrtstar-rs")),
               "hw0": records("hw0", "hw0", ("astar", "rrtstar"))}
    (out / "car" / "report").mkdir(parents=True)
    (out / "car" / "report" / "index.html").write_text("<!DOCTYPE html><title>car</title>")
    suites.write_suite_report(out, suite, results, ["movingai-shared (needs X)"], quick=True,
                              plots=False, seconds={"car": 12.5, "hw0": 3.0})
    return out


def test_the_suite_page_is_self_contained_and_links_each_part_page_that_exists(suite_run):
    page = (suite_run / "index.html").read_text()
    assert not re.search(r"(src|href)=\"(https?:)?//", page), "no network references"
    parser = Page()
    parser.feed(page)
    for ref in parser.refs:
        if not ref.startswith("#"):
            assert (suite_run / ref).resolve().is_file(), ref
    assert "car/report/index.html" in parser.refs
    assert "hw0/report/index.html" not in parser.refs       # that part wrote no page: no dead link
    assert "movingai-shared (needs X)" in page
    head, *rows = parser.tables["parts-table"]
    assert [(r[0][1], r[4][1]) for r in rows] == [("car", "12.5"), ("hw0", "3")]


def test_every_scenario_table_equals_suite_json(suite_run):
    summary = json.loads((suite_run / "suite.json").read_text())
    parser = Page()
    parser.feed((suite_run / "index.html").read_text())
    tables = [rows for name, rows in parser.tables.items() if name != "parts-table"]
    # a table per query class: q1 and q2 are unlike (no lettered case), never pooled
    assert len(tables) == len(summary["scenarios"]) == 4
    assert [(s["part"], s["class"]) for s in summary["scenarios"]] == [
        ("car", "q1"), ("car", "q2"), ("hw0", "q1"), ("hw0", "q2")]
    for (head, *rows), scenario in zip(tables, summary["scenarios"]):
        titles = [c[1] for c in head]
        assert titles[:5] == ["planner", "runs", "success %", "valid %", "invalid"]
        assert titles[5:] == [c[0] for c in suites.COLUMNS]
        assert len(rows) == len(scenario["rows"])
        for row, want in zip(rows, scenario["rows"]):
            cells = dict(zip(titles, row))
            assert cells["planner"][1] == want["planner"]
            assert float(cells["success %"][2]) == pytest.approx(want["success"])
            assert float(cells["valid %"][2]) == pytest.approx(want["valid"])
            for heading, *_ in suites.COLUMNS:
                value = cells[heading][2]
                assert (value == "") == (want[heading] is None), heading
                if value:
                    assert float(value) == pytest.approx(want[heading]), heading
    car_q1, car_q2 = ({r["planner"]: r for r in s["rows"]} for s in summary["scenarios"][:2])
    assert car_q1["hybrid-astar"]["invalid"] == 1 and car_q2["hybrid-astar"]["invalid"] == 0
    assert car_q1["rrtstar-rs"]["success"] == 1.0 and car_q2["rrtstar-rs"]["success"] == 0.5
    assert car_q1["rrtstar-rs"]["length m"] == pytest.approx(11.5)   # its own query's runs only


@pytest.mark.slow          # a Chromium start takes 5-12 s on a loaded 2-core machine
def test_the_suite_page_in_a_real_browser_loads_cleanly_and_sorts(suite_run):
    sync_api = chromium_page()
    summary = json.loads((suite_run / "suite.json").read_text())
    with sync_api.sync_playwright() as p:
        browser = p.chromium.launch(executable_path=CHROMIUM, args=["--no-sandbox"])
        try:
            page = browser.new_page()
            errors, failed = [], []
            page.on("console", lambda m: errors.append(m.text) if m.type == "error" else None)
            page.on("pageerror", lambda e: errors.append(str(e)))
            page.on("requestfailed", lambda r: failed.append(r.url))
            page.goto((suite_run / "index.html").as_uri())
            page.wait_for_load_state("load")
            assert not errors and not failed, (errors, failed)
            tables = page.eval_on_selector_all(
                "table.scenario-table", "ts => ts.map(t => Array.from(t.tBodies[0].rows).map("
                "r => r.cells[0].innerText))")
            assert tables == [[r["planner"] for r in s["rows"]] for s in summary["scenarios"]]
            # clicking "time ms" sorts the first scenario's rows by it, numbers as numbers
            heads = page.eval_on_selector_all("table.scenario-table >> nth=0 >> th", "hs => hs.map(h => h.innerText)")
            col = heads.index("time ms")
            page.click(f"table.scenario-table >> nth=0 >> th >> nth={col}")
            page.click(f"table.scenario-table >> nth=0 >> th >> nth={col}")
            values = page.eval_on_selector_all(
                "table.scenario-table >> nth=0 >> tbody tr",
                f"rows => rows.map(r => Number(r.cells[{col}].getAttribute('data-value')))")
            assert values == sorted((r["time ms"] for r in summary["scenarios"][0]["rows"]), reverse=True)
            page.click("a[href='car/report/index.html']")
            page.wait_for_load_state("load")
            assert page.title() == "car"
            assert not errors, errors
        finally:
            browser.close()
