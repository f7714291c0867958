"""DIR/index.html of a suite run: one self-contained page (inline CSS and JS, no network, pictures
linked relatively) joining the parts: per scenario (part and world) the suite table, sortable,
its anytime curves, and a link to the part's own bench page (DIR/PART/report/index.html), with
the per-part wall times and the parts skipped."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from navfw.bench.html_report import SCRIPT, STYLE, _cell, _e
from navfw.files import write_text_atomic


def write_suite_html(out: Path, summary: dict[str, Any], what: dict[str, str],
                     columns: tuple[tuple[str, Any, bool, str], ...]) -> Path:
    """Write OUT/index.html from the suite summary (suite.json's content); `what` maps a part to
    its one-line description, `columns` is navfw.bench.suite.COLUMNS (heading, value, solved
    only, format). Returns the page's path."""
    title = f"Suite {summary['suite']}" + (" (quick)" if summary.get("quick") else "")
    parts = list(dict.fromkeys(s["part"] for s in summary["scenarios"]))
    body = [f"<h1>{_e(title)}</h1>", f"<p>{_e(summary.get('description', ''))}</p>",
            _parts_table(out, parts, summary, what),
            "<nav>" + "".join(f"<a href=\"#{_anchor(s)}\">{_e(s['part'])} / {_e(s['world'])}</a>"
                              for s in summary["scenarios"]) + "</nav>"]
    for s in summary["scenarios"]:
        body.append(_scenario(out, s, what.get(s["part"], ""), columns))
    if summary.get("skipped"):
        body.append("<p class=\"note\">Skipped: " + "; ".join(_e(x) for x in summary["skipped"]) + "</p>")
    body.append("<p class=\"note\">success = solved; valid = solved and the world's own check of the "
                "true footprint along the path passes; time columns are medians over all runs, the "
                "others over solved runs; '-' = not measured by these records. Click a header to "
                "sort. Also: <a href=\"suite.md\">suite.md</a>, <a href=\"suite.json\">suite.json</a>."
                "</p>")
    page = ("<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
            "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">"
            f"<title>{_e(title)} - navfw suite</title><style>{STYLE}</style></head><body>\n"
            + "\n".join(body) + f"\n<script>{SCRIPT}</script>\n</body></html>\n")
    target = out / "index.html"
    write_text_atomic(target, page, "suite HTML report")
    return target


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
                    + _cell(len(scenarios), "int") + _cell(runs, "int")
                    + _cell(seconds.get(part), "num") + "</tr>")
    return ("<div class=\"scroll\"><table id=\"parts-table\" class=\"sortable\"><thead><tr>"
            "<th class=\"text\">part (its bench page)</th><th class=\"text\">what</th>"
            "<th class=\"num\">scenarios</th><th class=\"num\">runs</th>"
            "<th class=\"num\">wall s</th></tr></thead><tbody>" + "".join(rows)
            + "</tbody></table></div>")


def _scenario(out: Path, s: dict[str, Any], what: str, columns: tuple) -> str:
    """One scenario's heading, table and anytime picture."""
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
    runs = sum(r["runs"] for r in s["rows"])
    picture = f"anytime-{s['part']}-{s['world']}.png"
    figure = (f"<figure><img src=\"{_e(picture)}\" alt=\"anytime curves, {_e(s['part'])} / "
              f"{_e(s['world'])}\" loading=\"lazy\"><figcaption>best path cost against planning "
              f"time, median over seeds, per planner and query ({_e(picture)})</figcaption></figure>"
              if (out / picture).is_file() else "")
    return (f"<section class=\"scenario\" id=\"{_anchor(s)}\"><h2>{_e(s['part'])} / {_e(s['world'])}</h2>"
            f"<p>{_e(what)}. {runs} runs, {s.get('queries', '?')} queries; "
            f"{_part_link(out, s['part'], 'the part page')} has every picture and each query's paths.</p>"
            f"<div class=\"scroll\"><table class=\"sortable scenario-table\" data-part=\"{_e(s['part'])}\" "
            f"data-world=\"{_e(s['world'])}\"><thead><tr>{head}</tr></thead><tbody>{''.join(rows)}"
            f"</tbody></table></div>{figure}</section>")


def _how(fmt: str) -> str:
    """html_report's cell kind for a suite column format ("ms" stays, "fN" is a number)."""
    return "ms" if fmt == "ms" else "num"
