"""mkdocs hook: write the reference parts of the docs from navfw itself at build time.

- `<!-- navfw-cli-reference -->` becomes one section per `navfw` sub-command: its description,
  its usage line and a table of every positional argument and option with its help text, read
  from `navfw.cli.make_parser()`.
- `<!-- navfw-params KIND NAME -->` becomes the table of that plugin's declared parameters
  (name, accepted values, default, help), read from the installed plugin as `navfw show` does.

So the docs can never list a flag or parameter the program does not have, or miss one it has;
a marker naming a plugin that does not load fails the build. It also adds the pages of
OPTIONAL_PAGES to the nav when they exist.
"""

from __future__ import annotations

import argparse
import os
import re

MARKER = "<!-- navfw-cli-reference -->"
LAYERS_MARKER = "<!-- navfw-layers -->"
MOVED_MARKER = "<!-- navfw-moved -->"
PARAMS = re.compile(r"^<!-- navfw-params (\w+) ([\w-]+) -->$", re.M)


#: Pages written on other branches, where they join the nav when they are present (so merging a
#: branch that adds one needs no edit of mkdocs.yml): file -> (nav section, title).
OPTIONAL_PAGES = {
    "plugin-guide.md": ("Writing plugins", "Plugin guide (navfw new, navfw check)"),
    "plugin-contract.md": ("Writing plugins", "The plugin contract"),
    "se2.md": ("Using navfw", "Headings and car-like robots (SE(2))"),
    "kinematic.md": ("Using navfw", "Oriented runs and comparisons"),
    "reliability.md": ("Using navfw", "Reliability: limits, kills, exit codes"),
    "speed.md": ("Benchmarking", "Speed of the grid planners"),
    "metrics.md": ("Benchmarking", "Metrics and smoothing"),
    "api/testing.md": ("API reference", "Conformance kit (navfw.testing)"),
}


def on_config(config):
    """Add each present OPTIONAL_PAGES page that mkdocs.yml's nav does not list yet."""
    docs = config["docs_dir"]
    listed = set(_nav_files(config["nav"]))
    for page, (section, title) in OPTIONAL_PAGES.items():
        if page in listed or not os.path.isfile(os.path.join(docs, page)):
            continue
        entries = next((item[section] for item in config["nav"]
                        if isinstance(item, dict) and section in item), None)
        if entries is None:
            entries = []
            config["nav"].append({section: entries})
        entries.append({title: page})
    return config


def _nav_files(nav):
    for item in nav or []:
        if isinstance(item, str):
            yield item
        elif isinstance(item, dict):
            for value in item.values():
                yield from ([value] if isinstance(value, str) else _nav_files(value))


def on_page_markdown(markdown: str, page, config, files) -> str:
    """Replace the markers with the generated reference (pages without them are left alone)."""
    if MARKER in markdown:
        markdown = markdown.replace(MARKER, cli_reference())
    if LAYERS_MARKER in markdown:
        markdown = markdown.replace(LAYERS_MARKER, layers_diagram())
    if MOVED_MARKER in markdown:
        markdown = markdown.replace(MOVED_MARKER, moved_table())
    return PARAMS.sub(lambda m: params_table(m.group(1), m.group(2)), markdown)


def layers_diagram() -> str:
    """navfw.layers.LAYERS as a mermaid diagram (top layer first) and a table of what each holds."""
    from navfw.layers import LAYERS

    lines = ["```mermaid", "flowchart TB"]
    for i, layer in reversed(list(enumerate(LAYERS))):
        names = ", ".join(m.removeprefix("navfw.") if m != "navfw" else "navfw (package)"
                          for m in layer.modules)
        lines.append(f'    L{i}["<b>{layer.name}</b><br/>{names}"]')
    for i in range(len(LAYERS) - 1, 0, -1):
        lines.append(f"    L{i} --> L{i - 1}")
    lines += ["```", "", "| layer | what lives there | modules and packages |", "|---|---|---|"]
    for layer in reversed(LAYERS):
        modules = ", ".join(f"`{m}`" for m in layer.modules)
        lines.append(f"| **{layer.name}** | {_cell(layer.summary)} | {modules} |")
    return "\n".join(lines)


def moved_table() -> str:
    """navfw.moved.MOVED as a table: each navfw 0.2 module path and where it lives now."""
    from navfw.moved import MOVED

    lines = ["| navfw 0.2 path | navfw 0.3 home |", "|---|---|"]
    for old, new in MOVED.items():
        lines.append(f"| `{old}` | {' and '.join(f'`{n}`' for n in new)} |")
    return "\n".join(lines)


def params_table(kind: str, name: str) -> str:
    """The parameters of plugin `name` of `kind` as a Markdown table."""
    from navfw import registry
    from navfw.commands.show import _default

    specs = registry.load(registry.check_kind(kind), name).param_specs()
    if not specs:
        return f"`{name}` has no parameters."
    lines = ["| parameter | values | default | meaning |", "|---|---|---|---|"]
    lines += [f"| `{s.name}` | {_cell(s.describe_type())} | {_cell(_default(s.default))} | {_cell(s.help)} |"
              for s in specs]
    return "\n".join(lines)


def cli_reference() -> str:
    """Markdown for every sub-command of `navfw`, in the order `navfw --help` lists them."""
    from navfw.cli import make_parser

    os.environ.setdefault("COLUMNS", "100")
    parser = make_parser()
    (sub,) = [a for a in parser._actions if isinstance(a, argparse._SubParsersAction)]
    sections = [_command("navfw", parser, top=True)]
    for name, command in sub.choices.items():
        sections.append(_command(f"navfw {name}", command))
    return "\n\n".join(sections)


def _command(title: str, parser: argparse.ArgumentParser, top: bool = False) -> str:
    description = (parser.description or "").strip()
    usage = parser.format_usage().replace("usage: ", "", 1).strip()
    lines = [f"### `{title}`", "", description, "", "```text", usage, "```", ""]
    rows = [_row(action) for action in parser._actions
            if not isinstance(action, (argparse._HelpAction, argparse._SubParsersAction))]
    if top:
        rows.append(("`COMMAND`", "one of the sub-commands below"))
    if rows:
        lines += ["| argument | meaning |", "|---|---|"]
        lines += [f"| {flag} | {_cell(text)} |" for flag, text in rows]
    return "\n".join(lines)


def _row(action: argparse.Action) -> tuple[str, str]:
    if action.option_strings:
        metavar = "" if action.nargs == 0 else f" {action.metavar or action.dest.upper()}"
        flag = ", ".join(f"`{s}{metavar}`" for s in action.option_strings)
    else:
        flag = f"`{action.metavar or action.dest}`"
    text = action.help or ""
    if action.choices and not isinstance(action.choices, dict):
        text += f" (one of: {', '.join(map(str, action.choices))})"
    return flag, text % {"default": action.default, "prog": ""} if "%(" in text else text


def _cell(text: str) -> str:
    return " ".join(text.split()).replace("|", "\\|")
