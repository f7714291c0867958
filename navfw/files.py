"""Reading the files users name (maps, scenes, scenarios, experiments, results).

Every reader goes through here so that a missing file, a directory, unreadable or non-UTF-8
content and malformed TOML all give the same kind of one-line BadInput naming the file.
"""

from __future__ import annotations

import math
from contextlib import contextmanager
from pathlib import Path
from typing import Any, Iterator

from navfw.errors import BadInput, OutputFailed


def read_text(path: str | Path, what: str) -> str:
    """The UTF-8 text of the `what` file at `path` (e.g. what="scene file")."""
    path = Path(path)
    name = f"{what} {str(path)!r}"
    if path.exists():
        check_regular_file(path, what)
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


# ------------------------------------------------------------------------ writing outputs

#: The one-line cause of the write failures a user can act on (by errno name).
_WRITE_CAUSES = {"ENOSPC": "the disk is full (ENOSPC)",
                 "EFBIG": "the file is larger than allowed (EFBIG: file-size limit)",
                 "EDQUOT": "the disk quota is exceeded (EDQUOT)",
                 "EACCES": "permission denied (EACCES)", "EPERM": "permission denied (EPERM)",
                 "EROFS": "the file system is read-only (EROFS)",
                 "EISDIR": "it is a directory (EISDIR)", "ENOENT": "its folder does not exist (ENOENT)"}


def write_cause(exc: OSError) -> str:
    """The cause of a failed write in words, naming its errno (ENOSPC, EFBIG, ...)."""
    import errno as errno_mod

    name = errno_mod.errorcode.get(exc.errno or 0, "")
    return _WRITE_CAUSES.get(name) or (f"{exc.strerror} ({name})" if exc.strerror and name
                                       else str(exc) or type(exc).__name__)


@contextmanager
def atomic_output(path: str | Path, what: str = "output") -> Iterator[Path]:
    """Yield a temporary path next to `path` to write; rename it over `path` on success.

    On any error (a full disk, a kill of the writer's exception path, a bug) the temporary file
    is removed, so `path` is either its old content or the whole new one, never a torn file. The
    temporary name keeps the suffix (matplotlib and Pillow choose the format from it). An
    OSError becomes OutputFailed naming the file and the cause (ENOSPC, EFBIG, ...).
    """
    import os
    import tempfile

    path = Path(path)
    try:
        fd, name = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp" + path.suffix,
                                    dir=path.parent if str(path.parent) else ".")
        os.close(fd)
    except OSError as exc:
        raise OutputFailed(f"cannot write the {what} {str(path)!r}: {write_cause(exc)}") from None
    tmp = Path(name)
    try:
        yield tmp
        os.chmod(tmp, 0o644)
        os.replace(tmp, path)
    except OSError as exc:
        _remove(tmp)
        raise OutputFailed(f"cannot write the {what} {str(path)!r}: {write_cause(exc)}") from None
    except BaseException:
        _remove(tmp)
        raise


def json_safe(value: Any) -> Any:
    """`value` with every non-finite float (inf, nan) replaced by None, so it is valid JSON
    (null: not defined, e.g. the tracking error of a run whose state overflowed)."""
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if isinstance(value, dict):
        return {k: json_safe(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [json_safe(v) for v in value]
    return value


def write_text_atomic(path: str | Path, text: str, what: str = "output") -> Path:
    """Write `text` to `path` through atomic_output (flushed to disk before the rename)."""
    with atomic_output(path, what) as tmp:
        with open(tmp, "w", encoding="utf-8") as f:
            f.write(text)
            f.flush()
            import os
            os.fsync(f.fileno())
    return Path(path)


def _remove(path: Path) -> None:
    try:
        path.unlink()
    except OSError:
        pass


def check_writable_folder(path: str | Path, what: str) -> Path:
    """Create the folder `path` if needed and prove it can hold a new file (BadInput otherwise).

    Called before any work, so an unwritable --out costs nothing; the folders it creates are
    remembered so that a command that then fails removes them again if they stayed empty.
    """
    import os
    import tempfile

    path = Path(path)
    if path.exists() and not path.is_dir():
        raise BadInput(f"{what} {str(path)!r}: exists and is not a directory (give a folder)")
    missing = []
    probe = path
    while not probe.exists() and probe != probe.parent:
        missing.append(probe)
        probe = probe.parent
    try:
        path.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise BadInput(f"{what} {str(path)!r}: cannot create the folder ({write_cause(exc)})") from None
    CREATED_FOLDERS.extend(reversed(missing))
    try:
        fd, name = tempfile.mkstemp(prefix=".navfw-write-check.", dir=path)
        os.close(fd)
        os.unlink(name)
    except OSError as exc:
        raise BadInput(f"{what} {str(path)!r}: cannot write there ({write_cause(exc)})") from None
    return path


def check_writable_file(path: str | Path, what: str) -> Path:
    """BadInput unless a file can be written at `path` (not a directory; its folder writable)."""
    path = Path(path)
    if path.is_dir():
        raise BadInput(f"{what} {str(path)!r}: is a directory; give a file name")
    check_writable_folder(path.parent if str(path.parent) else Path("."), f"{what} {str(path)!r}: its folder")
    return path


#: Folders created by check_writable_folder in this process (newest last).
CREATED_FOLDERS: list[Path] = []


def remove_created_empty_folders() -> None:
    """Remove the folders this command created that are still empty (after a failure)."""
    import os

    for folder in reversed(CREATED_FOLDERS):
        try:
            os.rmdir(folder)
        except OSError:
            pass
    CREATED_FOLDERS.clear()


def check_regular_file(path: str | Path, what: str) -> Path:
    """BadInput unless `path` is an existing regular file (a FIFO or device would hang or never
    end: /dev/zero, a named pipe)."""
    import stat

    path = Path(path)
    try:
        mode = path.stat().st_mode
    except FileNotFoundError:
        raise BadInput(f"{what} {str(path)!r} does not exist") from None
    except OSError as exc:
        raise BadInput(f"{what} {str(path)!r} cannot be read ({exc.strerror or exc})") from None
    if stat.S_ISDIR(mode):
        raise BadInput(f"{what} {str(path)!r} is a directory, not a file")
    if not stat.S_ISREG(mode):
        raise BadInput(f"{what} {str(path)!r} is not a regular file (a device, FIFO or socket)")
    return path


def save_figure(fig: Any, path: str | Path, what: str = "picture", **savefig_args: Any) -> Path:
    """fig.savefig through atomic_output: a kill mid-write never leaves a torn picture."""
    path = Path(path)
    with atomic_output(path, what) as tmp:
        fig.savefig(tmp, format=path.suffix.lstrip(".").lower() or "png", **savefig_args)
    return path
