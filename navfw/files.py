"""Reading the files users name (maps, scenes, scenarios, experiments, results).

Every reader goes through here so that a missing file, a directory, unreadable or non-UTF-8
content and malformed TOML all give the same kind of one-line BadInput naming the file.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from navfw.errors import BadInput


def read_text(path: str | Path, what: str) -> str:
    """The UTF-8 text of the `what` file at `path` (e.g. what="scene file")."""
    path = Path(path)
    name = f"{what} {str(path)!r}"
    try:
        return path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise BadInput(f"{name} does not exist") from None
    except IsADirectoryError:
        raise BadInput(f"{name} is a directory, not a file") from None
    except UnicodeDecodeError:
        raise BadInput(f"{name} is not UTF-8 text") from None
    except OSError as exc:
        raise BadInput(f"{name} cannot be read ({exc.strerror or exc})") from None


def parse_toml(text: str, where: str) -> dict[str, Any]:
    """TOML text as a dict; a syntax error is a BadInput naming `where` and the line."""
    import tomllib

    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise BadInput(f"{where}: malformed TOML: {exc}") from None


def read_toml(path: str | Path, what: str) -> dict[str, Any]:
    """read_text + parse_toml."""
    return parse_toml(read_text(path, what), str(path))


def required_file(plugin: Any, field: str, example: str) -> Path:
    """The file a plugin parameter names, made absolute and stored back into its params, so
    result.json records a path that replays from any folder; BadInput when it is not given."""
    from dataclasses import replace

    value = getattr(plugin.params, field)
    if not value:
        raise BadInput(f"{plugin.label()}: give the {example}")
    path = Path(value).expanduser().resolve()
    plugin.params = replace(plugin.params, **{field: str(path)})
    return path
