"""DIR/report/index.html: one self-contained page of a benchmark (no network: inline CSS and
JS, pictures linked relatively) with the summary tables (sortable by clicking a header), every
report picture, and a per-query view with each planner's path drawn on the world and links to
the runs' records (their result.json where a run wrote one)."""

from __future__ import annotations

import html
import json
import math
from pathlib import Path
from typing import Any

from navfw.files import write_text_atomic

#: Group columns: (summary key, header, how to show it). Keys other code adds to a group (a
#: plain number or text) are shown after these, so new metrics appear without a change here.
GROUP_COLUMNS = (
    ("world", "world", "text"), ("query_class", "query class", "text"), ("queries", "queries", "int"),
    ("planner", "planner", "text"), ("runs", "runs", "int"), ("solved", "solved", "int"),
    ("success_rate", "success %", "pct"), ("valid_rate", "valid %", "pct"), ("invalid", "invalid", "int"),
    ("time_median", "time ms (median)", "ms"),
    ("time_iqr", "time ms (IQR)", "ms"), ("overhead_median", "overhead ms (median)", "ms"),
    ("gap_median", "cost gap % (median)", "pct"),
    ("length_median", "length m (median)", "num"), ("length_iqr", "length m (IQR)", "num"),
    ("crashed", "crashed", "int"), ("killed", "killed", "int"), ("stopped_by", "stopped by", "counts"),
)
#: Pictures of DIR/report/ in the order the page shows them, with a caption.
PICTURES = (
    ("success_vs_budget.png", "Success rate against the planning-time budget"),
    ("time_box.png", "Planning time per run, per query class"),
    ("cost_gap_box.png", "Path cost above the best known cost, per query class"),
    ("length_box.png", "Path length per solved run, per query"),
)

STYLE = """
body{font-family:system-ui,-apple-system,"Segoe UI",sans-serif;margin:1.5em auto;max-width:1300px;
padding:0 1em;color:#222;line-height:1.4}
h1{font-size:1.5em}h2{font-size:1.2em;margin-top:1.8em;border-bottom:1px solid #ddd}
table{border-collapse:collapse;font-size:.85em;margin:.5em 0}
th,td{border:1px solid #ccc;padding:.25em .5em;text-align:right;white-space:nowrap}
th{white-space:normal;vertical-align:bottom;min-width:3em}h3{font-size:1.05em;margin:1.2em 0 .3em}
td.text,th.text{text-align:left}th{background:#f0f0f0;cursor:pointer;user-select:none}
th.asc::after{content:" \\25B2"}th.desc::after{content:" \\25BC"}
tr:nth-child(even) td{background:#fafafa}.scroll{overflow-x:auto}
figure{margin:1em 0}figure img{max-width:100%;border:1px solid #eee}
figcaption{font-size:.9em;color:#555}.bad{color:#b00020}.note{color:#555;font-size:.9em}
nav a{margin-right:1em}select{font-size:1em;padding:.2em}
"""

SCRIPT = """
function cellValue(td){const v=td.getAttribute('data-value');
  if(v===null||v===''){return null}const n=Number(v);return isNaN(n)?v.toLowerCase():n}
function sortTable(th){const table=th.closest('table');const body=table.tBodies[0];
  const col=Array.prototype.indexOf.call(th.parentNode.children,th);
  const asc=!th.classList.contains('asc');
  table.querySelectorAll('th').forEach(h=>h.classList.remove('asc','desc'));
  th.classList.add(asc?'asc':'desc');
  const rows=Array.from(body.rows);
  rows.sort((a,b)=>{const x=cellValue(a.cells[col]),y=cellValue(b.cells[col]);
    if(x===y)return 0;if(x===null)return 1;if(y===null)return -1;
    return (x<y?-1:1)*(asc?1:-1)});
  rows.forEach(r=>body.appendChild(r))}
document.querySelectorAll('table.sortable th').forEach(th=>th.addEventListener('click',()=>sortTable(th)));
const pick=document.getElementById('query-pick');
function showQuery(){document.querySelectorAll('section.query').forEach(s=>{
  s.hidden=(s.id!==pick.value)})}
if(pick){pick.addEventListener('change',showQuery);showQuery()}
"""


def write_html(out: Path, records: list[dict[str, Any]], summary: dict[str, Any]) -> Path:
    """Write OUT/report/index.html (and OUT/report/runs/ID.json for the runs it links)."""
    report = out / "report"
    name = _experiment_name(out)
    links = _run_links(report, records)
    body = [f"<h1>{_e(name)}</h1>",
            f"<p>{summary['runs']} runs of {len(summary['planners'])} planners on "
            f"{len(summary['queries'])} queries of {len(summary['worlds'])} world(s), read from "
            f"<a href=\"../runs.jsonl\">runs.jsonl</a> (also: <a href=\"summary.json\">summary.json</a>, "
            f"<a href=\"summary.txt\">summary.txt</a>).</p>",
            "<nav><a href=\"#groups\">summary</a><a href=\"#queries\">per query</a>"
            "<a href=\"#pictures\">pictures</a><a href=\"#paths\">paths per query</a></nav>",
            "<h2 id=\"groups\">Per world, query class and planner</h2>",
            "<p class=\"note\">A query class pools alike queries only (hw0's coarse cases, its fine "
            "cases, one random generator). The cost gap compares each solved run with its own "
            "query's best known cost, so it reads alike across a class's queries; the length "
            "columns span the class's queries' own lengths (per query: the table and pictures "
            "below). Click a header to sort.</p>",
            _groups_table(summary), "<h2 id=\"queries\">Per query: gap of each planner's median path cost "
            "to the best known cost</h2>", _queries_table(summary),
            "<h2 id=\"pictures\">Pictures</h2>", _pictures(report),
            "<h2 id=\"paths\">Paths per query</h2>", _query_views(report, records, summary, links)]
    return write_page(report / "index.html", f"{name} - navfw benchmark", body, "HTML report")


def write_page(target: Path, title: str, body: list[str], what: str) -> Path:
    """Write one self-contained page: `body`'s HTML with the shared style and the sorting and
    query-picking script inline (no network)."""
    page = ("<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
            "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">"
            f"<title>{_e(title)}</title><style>{STYLE}</style></head><body>\n"
            + "\n".join(body) + f"\n<script>{SCRIPT}</script>\n</body></html>\n")
    write_text_atomic(target, page, what)
    return target


def _experiment_name(out: Path) -> str:
    try:
        data = json.loads((out / "experiment.json").read_text())
        return str(data.get("name") or out.name)
    except (OSError, ValueError, AttributeError):
        return out.name


def _e(text: Any) -> str:
    return html.escape(str(text), quote=True)


def _show(value: Any, how: str) -> tuple[str, str]:
    """(cell text, sort value) of a summary value."""
    if value is None or (isinstance(value, float) and not math.isfinite(value)):
        return "-", ""
    if how == "pct":
        return f"{100 * value:.1f}", repr(float(value))
    if how == "ms":
        v = 1000 * float(value)
        return (f"{v:.0f}" if abs(v) >= 1000 else f"{v:.3f}"), repr(float(value))
    if how == "num":
        return f"{float(value):.3f}", repr(float(value))
    if how == "int":
        return str(int(value)), str(int(value))
    if how == "counts":
        text = ", ".join(f"{k} {v}" for k, v in sorted(value.items())) if value else "-"
        return text, text if value else ""
    if isinstance(value, bool):
        return str(value).lower(), str(int(value))
    if isinstance(value, (int, float)):
        return (f"{value:.4g}" if isinstance(value, float) else str(value)), repr(value)
    return str(value), str(value)


def _cell(value: Any, how: str) -> str:
    text, key = _show(value, how)
    cls = "text" if how in ("text", "counts") else "num"
    return f"<td class=\"{cls}\" data-value=\"{_e(key)}\">{_e(text)}</td>"


def group_columns(summary: dict[str, Any]) -> list[tuple[str, str, str]]:
    """The group table's columns: the known ones present, then any other plain value."""
    known = {k for k, _, _ in GROUP_COLUMNS} | {"valid"}
    cols = [c for c in GROUP_COLUMNS if any(c[0] in g for g in summary["groups"])]
    extra: dict[str, None] = {}
    metrics: dict[str, None] = {}
    for g in summary["groups"]:
        for k, v in g.items():
            if k not in known and (isinstance(v, (int, float, str)) or v is None):
                extra.setdefault(k, None)
        for k, v in (g.get("metrics") or {}).items():   # each metric's median, a column each
            if v is not None:
                metrics.setdefault(k, None)
    return (cols + [(k, k.replace("_", " "), "auto") for k in extra]
            + [(f"metrics.{k}", f"{k} (median)", "auto") for k in metrics])


def _value(group: dict[str, Any], key: str) -> Any:
    """A group's value for a column key ("metrics.NAME": that metric's median)."""
    if key.startswith("metrics."):
        return (group.get("metrics") or {}).get(key[len("metrics."):])
    return group.get(key)


def _groups_table(summary: dict[str, Any]) -> str:
    cols = group_columns(summary)
    head = "".join(f"<th class=\"{'text' if how in ('text', 'counts') else 'num'}\" data-key=\"{k}\">"
                   f"{_e(title)}</th>" for k, title, how in cols)
    rows = []
    for g in summary["groups"]:
        bad = " class=\"bad\"" if g.get("crashed") or g.get("killed") else ""
        rows.append(f"<tr{bad}>" + "".join(_cell(_value(g, k), how) for k, _, how in cols) + "</tr>")
    return (f"<div class=\"scroll\"><table id=\"groups-table\" class=\"sortable\"><thead><tr>{head}"
            f"</tr></thead><tbody>{''.join(rows)}</tbody></table></div>")


def _queries_table(summary: dict[str, Any]) -> str:
    planners = summary["planners"]
    head = ("<th class=\"text\">world</th><th class=\"text\">query</th><th class=\"text\">query class</th>"
            "<th class=\"num\">best known cost</th>"
            + "".join(f"<th class=\"num\" data-planner=\"{_e(p)}\">{_e(p)} gap %</th>" for p in planners))
    rows = []
    for q in summary["queries"]:
        proven = q["optimal"] is not None and q["best_cost"] is not None and q["optimal"] <= q["best_cost"]
        best, key = _show(q["best_cost"], "num")
        cells = [_cell(q["world"], "text"), f"<td class=\"text\" data-value=\"{_e(q['query'])}\">"
                 f"<a href=\"#{_anchor(q['world'], q['query'])}\" onclick=\"pick.value=this.hash.slice(1);"
                 f"showQuery()\">{_e(q['query'])}</a></td>", _cell(q.get("query_class"), "text"),
                 f"<td class=\"num\" data-value=\"{key}\">{best}{'*' if proven else ''}</td>"]
        for p in planners:
            s = q["planners"].get(p)
            if s is None:
                cells.append("<td data-value=\"\"></td>")
            elif s["gap_median"] is None:
                cells.append(f"<td class=\"bad\" data-value=\"\">{'crashed' if s.get('crashed') else 'unsolved'}</td>")
            else:
                cells.append(f"<td data-value=\"{s['gap_median']!r}\">{100 * s['gap_median']:+.1f}</td>")
        rows.append("<tr>" + "".join(cells) + "</tr>")
    return ("<p class=\"note\">* = the best known cost is the proven optimum. Gap: the median of the "
            "planner's solved runs' costs over the best known, in %.</p>"
            f"<div class=\"scroll\"><table id=\"queries-table\" class=\"sortable\"><thead><tr>{head}"
            f"</tr></thead><tbody>{''.join(rows)}</tbody></table></div>")


def _pictures(report: Path) -> str:
    known = {name for name, _ in PICTURES}
    found = [(n, c) for n, c in PICTURES if (report / n).is_file()]
    found += [(p.name, p.stem.replace("_", " ")) for p in sorted(report.glob("*.png")) if p.name not in known]
    found += [(f"anytime/{p.name}", f"best cost against time, {p.stem.replace('__', ': ')}")
              for p in sorted(report.glob("anytime/*.png"))]
    if not found:
        return "<p class=\"note\">No pictures (the benchmark ran with --no-plots).</p>"
    return "\n".join(f"<figure><img src=\"{_e(n)}\" alt=\"{_e(c)}\" loading=\"lazy\">"
                     f"<figcaption>{_e(c)} ({_e(n)})</figcaption></figure>" for n, c in found)


def _anchor(world: str, query: str) -> str:
    return "q-" + "".join(c if c.isalnum() or c in "-_" else "_" for c in f"{world}--{query}")


def _run_links(report: Path, records: list[dict[str, Any]]) -> dict[str, str]:
    """Record id -> the link to the run's result: its result.json where the run wrote one (a
    `result` path relative to DIR), else its record, written to report/runs/ID.json."""
    from navfw.bench.shown import shown_runs

    links: dict[str, str] = {}
    folder = report / "runs"
    for runs in shown_runs(records).values():
        for r in runs.values():
            rid = str(r.get("id") or "")
            if not rid:
                continue
            if r.get("result"):
                links[rid] = "../" + str(r["result"])
                continue
            folder.mkdir(parents=True, exist_ok=True)
            write_text_atomic(folder / f"{rid}.json", json.dumps(r, indent=1) + "\n", "run record")
            links[rid] = f"runs/{rid}.json"
    return links


def _query_views(report: Path, records: list[dict[str, Any]], summary: dict[str, Any],
                 links: dict[str, str]) -> str:
    from navfw.bench.shown import picture_name, shown_runs

    shown = shown_runs(records)
    options, sections = [], []
    for q in summary["queries"]:
        w, name = q["world"], q["query"]
        anchor = _anchor(w, name)
        options.append(f"<option value=\"{anchor}\">{_e(w)}: {_e(name)}</option>")
        picture = report / "paths" / picture_name(w, name)
        img = (f"<figure><img src=\"paths/{_e(picture.name)}\" alt=\"paths on {_e(w)}: {_e(name)}\" "
               f"loading=\"lazy\"></figure>" if picture.is_file() else
               "<p class=\"note\">No picture of this query (at most 12 per world are drawn).</p>")
        rows = []
        for p in summary["planners"]:
            r = shown.get((w, name), {}).get(p)
            if r is None:
                continue
            runs = [x for x in records if x["world"] == w and x["query"] == name and x["planner"] == p]
            solved = sum(1 for x in runs if x["solved"])
            link = links.get(str(r.get("id")))
            ref = f"<a href=\"{_e(link)}\">seed {r['seed']}</a>" if link else f"seed {r['seed']}"
            rows.append("<tr>" + _cell(p, "text") + f"<td class=\"text\" data-value=\"{r['seed']}\">{ref}</td>"
                        + _cell(r["status"], "text") + _cell(r.get("path_length"), "num")
                        + _cell(r.get("path_cost"), "num") + _cell(r.get("time_s"), "ms")
                        + _cell(f"{solved}/{len(runs)}", "text") + "</tr>")
        table = ("<table class=\"sortable\"><thead><tr><th class=\"text\">planner</th><th class=\"text\">"
                 "run shown (its record)</th><th class=\"text\">status</th><th>length m</th><th>cost</th>"
                 "<th>time ms</th><th class=\"text\">solved runs</th></tr></thead><tbody>"
                 + "".join(rows) + "</tbody></table>")
        sections.append(f"<section class=\"query\" id=\"{anchor}\"><h3>{_e(w)}: {_e(name)} "
                        f"<span class=\"note\">({_e(q.get('query_class', ''))})</span></h3>{table}{img}</section>")
    pick = ("<p><label for=\"query-pick\">query: </label><select id=\"query-pick\">"
            + "".join(options) + "</select> <span class=\"note\">each planner's lowest-seed solved "
            "run, drawn on the world; the seed links to the run's record</span></p>")
    return pick + "\n".join(sections)
