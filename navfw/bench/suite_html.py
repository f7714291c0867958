"""DIR/index.html of a suite run: one self-contained page (inline CSS and JS, no network, pictures
linked relatively) joining the parts: per scenario (part and world) a sortable table per query class,
its anytime curves, and a link to the part's own bench page (DIR/PART/report/index.html), with
the per-part wall times and the parts skipped."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from navfw.bench.html_report import _cell, _e, write_page


def write_suite_html(out: Path, summary: dict[str, Any], what: dict[str, str],
                     columns: tuple[tuple[str, Any, bool, str], ...]) -> Path:
    """Write OUT/index.html from the suite summary (suite.json's content); `what` maps a part to
    its one-line description, `columns` is navfw.bench.suite.COLUMNS (heading, value, solved
    only, format). Returns the page's path."""
    title = f"Suite {summary['suite']}" + (" (quick)" if summary.get("quick") else "")
    parts = list(dict.fromkeys(s["part"] for s in summary["scenarios"]))
    body = [f"<h1>{_e(title)}</h1>", f"<p>{_e(summary.get('description', ''))}</p>",
            _parts_table(out, parts, summary, what),
            "<nav>" + "".join(f"<a href=\"#{_anchor(group[0])}\">{_e(key[0])} / {_e(key[1])}</a>"
                              for key, group in _worlds(summary)) + "</nav>"]
    for _, group in _worlds(summary):
        body.append(_world(out, group, what.get(group[0]["part"], ""), columns))
    if summary.get("skipped"):
        body.append("<p class=\"note\">Skipped: " + "; ".join(_e(x) for x in summary["skipped"]) + "</p>")
    body.append("<p class=\"note\">success = solved; valid = solved and the world's own check of the "
                "true footprint along the path passes; time columns are medians over all runs, the "
                "others over solved runs; '-' = not measured by these records. Click a header to "
                "sort. Also: <a href=\"suite.md\">suite.md</a>, <a href=\"suite.json\">suite.json</a>."
                "</p>")
    return write_page(out / "index.html", f"{title} - navfw suite", body, "suite HTML report")


def _anchor(scenario: dict[str, Any]) -> str:
    return "s-" + "".join(c if c.isalnum() or c in "-_" else "_"
                          for c in f"{scenario['part']}--{scenario['world']}")


def _part_link(out: Path, part: str, text: str) -> str:
    """A link to the part's bench page where it was written, else the text alone."""
    if (out / part / "report" / "index.html").is_file():
        return f"<a href=\"{_e(part)}/report/index.html\">{_e(text)}</a>"
    return _e(text)


def _parts_table(out: Path, parts: list[str], summary: dict[str, Any], what: dict[str, str]) -> str:
    seconds = summary.get("seconds") or {}
    rows = []
    for part in parts:
        scenarios = [s for s in summary["scenarios"] if s["part"] == part]
        runs = sum(r["runs"] for s in scenarios for r in s["rows"])
        rows.append("<tr>" + f"<td class=\"text\" data-value=\"{_e(part)}\">"
                    f"{_part_link(out, part, part)}</td>" + _cell(what.get(part, ""), "text")
                    + _cell(len({s["world"] for s in scenarios}), "int") + _cell(runs, "int")
                    + _cell(seconds.get(part), "auto") + "</tr>")
    return ("<div class=\"scroll\"><table id=\"parts-table\" class=\"sortable\"><thead><tr>"
            "<th class=\"text\">part (its bench page)</th><th class=\"text\">what</th>"
            "<th class=\"num\">scenarios</th><th class=\"num\">runs</th>"
            "<th class=\"num\">wall s</th></tr></thead><tbody>" + "".join(rows)
            + "</tbody></table></div>")


def _worlds(summary: dict[str, Any]) -> list[tuple[tuple[str, str], list[dict[str, Any]]]]:
    """The scenario entries (one per query class) grouped by part and world, in order."""
    groups: dict[tuple[str, str], list[dict[str, Any]]] = {}
    for s in summary["scenarios"]:
        groups.setdefault((s["part"], s["world"]), []).append(s)
    return list(groups.items())


def _world(out: Path, group: list[dict[str, Any]], what: str, columns: tuple) -> str:
    """One part/world: its heading, a table per query class, and its anytime picture."""
    first = group[0]
    runs = sum(r["runs"] for s in group for r in s["rows"])
    queries = first.get("world_queries", sum(s.get("queries", 0) for s in group))
    tables = "".join(_class_table(s, columns) for s in group)
    pictures = "".join(_anytime_figure(out, s) for s in group)
    return (f"<section class=\"scenario\" id=\"{_anchor(first)}\"><h2>{_e(first['part'])} / "
            f"{_e(first['world'])}</h2><p>{_e(what)}. {runs} runs, {queries} queries, one table per "
            "query class (alike queries: medians of unlike ones mean little); "
            f"{_part_link(out, first['part'], 'the part page')} has every picture and each query's "
            f"paths.</p>{tables}{pictures}</section>")


def _class_table(s: dict[str, Any], columns: tuple) -> str:
    """One query class's heading and sortable table."""
    heads = (["planner", "text"], ["runs", "num"], ["success %", "num"], ["valid %", "num"],
             ["invalid", "num"]) + tuple([c[0], "num"] for c in columns)
    head = "".join(f"<th class=\"{how}\">{_e(h)}</th>" for h, how in heads)
    rows = []
    for r in s["rows"]:
        cells = [_cell(r["planner"], "text"), _cell(r["runs"], "int"), _cell(r["success"], "pct"),
                 _cell(r["valid"], "pct"), _cell(r["invalid"], "int")]
        cells += [_cell(r.get(c[0]), _how(c[3])) for c in columns]
        bad = " class=\"bad\"" if r["invalid"] else ""
        rows.append(f"<tr{bad}>" + "".join(cells) + "</tr>")
    cls, names = s.get("class"), s.get("query_names") or []
    if cls is None:                 # a suite.json written before tables were per query class
        title = "all queries"
    elif names == [cls]:
        title = f"query {cls}"
    else:
        title = f"query class {cls}: " + ", ".join(names)
    return (f"<h3>{_e(title)}</h3><div class=\"scroll\"><table class=\"sortable scenario-table\" "
            f"data-part=\"{_e(s['part'])}\" data-world=\"{_e(s['world'])}\" "
            f"data-class=\"{_e(cls or '')}\"><thead><tr>{head}</tr></thead><tbody>{''.join(rows)}"
            "</tbody></table></div>")


def _anytime_figure(out: Path, s: dict[str, Any]) -> str:
    """The world's anytime picture where this entry names one that was written."""
    picture = s.get("anytime_picture")
    if not picture or not (out / picture).is_file():
        return ""
    return (f"<figure><img src=\"{_e(picture)}\" alt=\"anytime curves, {_e(s['part'])} / "
            f"{_e(s['world'])}\" loading=\"lazy\"><figcaption>best path cost against planning "
            f"time, median over seeds, per planner and query ({_e(picture)})</figcaption></figure>")


def _how(fmt: str) -> str:
    """html_report's cell kind for a suite column format ("ms" stays, "fN" is a number)."""
    return "ms" if fmt == "ms" else "num"
