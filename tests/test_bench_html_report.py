"""report/index.html: one self-contained page with the summary tables (sortable), every report
picture and a per-query view; checked as a file and, where Chromium and Playwright are
installed, in a real headless browser."""

from __future__ import annotations

import json
import re
import shutil
from html.parser import HTMLParser
from pathlib import Path

import pytest

from navfw.bench import report

CHROMIUM = next((p for p in ("/usr/bin/chromium", "/usr/bin/chromium-browser") if Path(p).exists()),
                shutil.which("chromium") or shutil.which("chromium-browser"))


def records():
    out = []
    for query, base in (("coarse-a", 4.0), ("coarse-b", 6.0), ("fine-a", 2.0)):
        for planner, extra, time_s in (("astar", 0.0, 0.001), ("astar-online", 0.0, 0.002),
                                       ("rrtstar", 0.3, 0.4)):
            for seed in range(3):
                solved = not (planner == "rrtstar" and query == "fine-a" and seed == 2)
                length = base + extra + 0.05 * seed * (planner == "rrtstar")
                out.append({"id": f"{query}-{planner}-{seed}", "world": "hw0", "query": query,
                            "case": query, "planner": planner, "seed": seed, "world_plugin": "hw0",
                            "world_params": {}, "start": [0.5, -1.5], "goal": [0.5, 0.5],
                            "status": "solved" if solved else "timeout", "solved": solved,
                            "time_s": time_s * (1 + seed), "wall_s": time_s * (1 + seed) + 0.05,
                            "path_length": length if solved else None,
                            "path_cost": length if solved else None, "optimal": None,
                            "path": [[0.5, -1.5], [0.5, 0.5]] if solved else []})
    return out


class Page(HTMLParser):
    """The page's tables (rows of (text, data-value) cells), links and external references."""

    def __init__(self):
        super().__init__()
        self.tables, self.refs, self.cell, self.table = {}, [], None, None

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if tag == "table":
            self.table = a.get("id") or f"table{len(self.tables)}"
            self.tables[self.table] = []
        elif tag == "tr" and self.table:
            self.tables[self.table].append([])
        elif tag in ("td", "th") and self.table:
            self.cell = [tag, "", a.get("data-value")]
        for key in ("src", "href"):
            if key in a:
                self.refs.append(a[key])
        if tag in ("link", "script") and a.get("src") or tag == "link":
            self.refs.append(a.get("src") or a.get("href"))

    def handle_data(self, data):
        if self.cell is not None:
            self.cell[1] += data

    def handle_endtag(self, tag):
        if tag in ("td", "th") and self.cell is not None:
            self.tables[self.table][-1].append(tuple(self.cell))
            self.cell = None
        elif tag == "table":
            self.table = None


@pytest.fixture(scope="module")
def bench(tmp_path_factory):
    out = tmp_path_factory.mktemp("bench")
    (out / "runs.jsonl").write_text("".join(json.dumps(r) + "\n" for r in records()))
    summary = report.write_report(out, records())
    return out, summary


def test_the_page_is_self_contained_and_links_only_files_that_exist(bench):
    out, _ = bench
    page = (out / "report" / "index.html").read_text()
    parser = Page()
    parser.feed(page)
    assert not re.search(r"(src|href)=\"(https?:)?//", page), "no network references"
    for ref in parser.refs:
        if ref.startswith("#"):
            continue
        assert (out / "report" / ref).resolve().is_file(), ref
    pictures = [r for r in parser.refs if r.endswith(".png")]
    for name in ("success_vs_budget.png", "time_box.png", "length_box.png", "cost_gap_box.png"):
        assert name in pictures
    assert {f"paths/hw0__{q}.png" for q in ("coarse-a", "coarse-b", "fine-a")} <= set(pictures)
    records_linked = [r for r in parser.refs if r.startswith("runs/")]
    assert len(records_linked) == 9              # each planner's shown run of each query
    shown = json.loads((out / "report" / records_linked[0]).read_text())
    assert shown["id"] in {r["id"] for r in records()}


def test_the_tables_hold_the_summary_per_query_class(bench):
    out, summary = bench
    parser = Page()
    parser.feed((out / "report" / "index.html").read_text())
    head, *rows = parser.tables["groups-table"]
    titles = [c[1] for c in head]
    assert len(rows) == len(summary["groups"]) == 6          # coarse and fine x 3 planners
    for row, group in zip(rows, summary["groups"]):
        cells = dict(zip(titles, row))
        assert cells["query class"][1] == group["query_class"]
        assert cells["planner"][1] == group["planner"]
        assert int(cells["runs"][2]) == group["runs"]
        assert float(cells["time ms (median)"][2]) == pytest.approx(group["time_median"])
        assert cells["time ms (median)"][1] == report._fmt(group["time_median"], 1000)
    classes = {(g["query_class"], g["planner"]): g for g in summary["groups"]}
    assert classes[("fine", "rrtstar")]["success_rate"] == pytest.approx(2 / 3)
    assert classes[("coarse", "astar")]["queries"] == 2
    head, *rows = parser.tables["queries-table"]
    assert [r[1][1] for r in rows] == [q["query"] for q in summary["queries"]]


def chromium_page():
    """A headless Chromium page through Playwright, or a skip saying what is missing."""
    sync_api = pytest.importorskip("playwright.sync_api", reason="Playwright is not installed "
                                   "(pip install playwright)")
    if CHROMIUM is None:
        pytest.skip("no Chromium to drive (apt-get install chromium)")
    return sync_api


def test_the_page_in_a_real_browser_loads_cleanly_sorts_and_matches_summary_json(bench):
    sync_api = chromium_page()
    out, _ = bench
    summary = json.loads((out / "report" / "summary.json").read_text())
    with sync_api.sync_playwright() as p:
        browser = p.chromium.launch(executable_path=CHROMIUM, args=["--no-sandbox"])
        try:
            page = browser.new_page()
            errors = []
            page.on("console", lambda m: errors.append(m.text) if m.type == "error" else None)
            page.on("pageerror", lambda e: errors.append(str(e)))
            failed = []
            page.on("requestfailed", lambda r: failed.append(r.url))
            page.goto((out / "report" / "index.html").as_uri())
            page.wait_for_load_state("load")
            assert not errors and not failed, (errors, failed)
            images = page.eval_on_selector_all("img", "els => els.map(e => [e.src, e.complete, "
                                               "e.naturalWidth])")
            page.evaluate("document.querySelectorAll('section.query').forEach(s => s.hidden = false)")
            page.evaluate("document.querySelectorAll('img').forEach(i => i.loading = 'eager')")
            page.wait_for_function("Array.from(document.images).every(i => i.complete)")
            images = page.eval_on_selector_all("img", "els => els.map(e => [e.src, e.naturalWidth])")
            assert images and all(width > 0 for _, width in images), images
            rows = page.eval_on_selector_all(
                "#groups-table tbody tr", "rows => rows.map(r => Array.from(r.cells).map(c => c.innerText))")
            heads = page.eval_on_selector_all("#groups-table th", "hs => hs.map(h => h.innerText)")
            col = {h: i for i, h in enumerate(heads)}
            assert [(r[col["query class"]], r[col["planner"]], int(r[col["runs"]])) for r in rows] == \
                [(g["query_class"], g["planner"], g["runs"]) for g in summary["groups"]]
            assert [r[col["success %"]] for r in rows] == \
                [f"{100 * g['success_rate']:.1f}" for g in summary["groups"]]
            # a click on a header sorts by it (numbers as numbers), a second click reverses
            page.click(f"#groups-table th:nth-child({col['time ms (median)'] + 1})")
            values = page.eval_on_selector_all(
                "#groups-table tbody tr", f"rows => rows.map(r => Number(r.cells[{col['time ms (median)']}]"
                ".getAttribute('data-value')))")
            assert values == sorted(g["time_median"] for g in summary["groups"])
            page.click(f"#groups-table th:nth-child({col['time ms (median)'] + 1})")
            values = page.eval_on_selector_all(
                "#groups-table tbody tr", f"rows => rows.map(r => Number(r.cells[{col['time ms (median)']}]"
                ".getAttribute('data-value')))")
            assert values == sorted((g["time_median"] for g in summary["groups"]), reverse=True)
            # the per-query view shows one query at a time, chosen from the list
            page.reload()
            page.select_option("#query-pick", label="hw0: fine-a")
            visible = page.eval_on_selector_all("section.query", "s => s.filter(x => !x.hidden).map(x => x.id)")
            assert visible == ["q-hw0--fine-a"]
            assert not errors, errors
        finally:
            browser.close()
