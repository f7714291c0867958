"""Numpy arrays in JSON: a compact, exact form for the drawings a result.json carries.

`pack(a)` gives {"dtype", "shape", "zlib_base64"} (the raw bytes, zlib-compressed, base64);
`unpack(d)` reverses it, and also accepts a plain nested list (older result files).

A packed form made in this process remembers the array its bytes were compressed from (a
private copy), and `unpack` returns a copy of that instead of decoding the text again: the same
values bit for bit, without the base64 and zlib round trip (a run that writes result.json and
draws plot.png from it unpacks a 16 M-cell map and a million expanded cells that way).
"""

from __future__ import annotations

import base64
import zlib
from typing import Any

import numpy as np

#: The dtypes a packed array may have (anything else is refused when reading a file).
DTYPES = ("bool", "uint8", "int32", "int64", "float32", "float64")


class Packed(dict):
    """A `pack`ed array's JSON form (a plain dict to json) that keeps the array it encodes."""

    __slots__ = ("array",)


def pack(a: Any, dtype: str | None = None) -> dict[str, Any]:
    """The JSON form of `a` (as `dtype` when given, e.g. float32 for drawings)."""
    arr = np.array(a, dtype=dtype, order="C")      # a copy: later changes to `a` do not leak in
    name = arr.dtype.name
    if name not in DTYPES:
        raise ValueError(f"cannot pack arrays of dtype {name}")
    data = base64.b64encode(zlib.compress(arr.tobytes(), 1)).decode("ascii")   # level 1: 4x faster than 6 on large grids, a few % larger
    packed = Packed(dtype=name, shape=list(arr.shape), zlib_base64=data)
    packed.array = arr
    return packed


def unpack(d: Any, *, dtype: Any = None) -> np.ndarray:
    """The array of a `pack`ed dict (or of a nested list); ValueError when malformed."""
    if isinstance(d, Packed):
        return d.array.copy() if dtype is None else d.array.astype(dtype)
    if isinstance(d, dict):
        if d.get("dtype") not in DTYPES:
            raise ValueError(f"packed array has an unknown dtype {d.get('dtype')!r}")
        shape = tuple(int(n) for n in d["shape"])
        raw = zlib.decompress(base64.b64decode(d["zlib_base64"]))
        arr = np.frombuffer(raw, dtype=d["dtype"]).reshape(shape)
        return arr.copy() if dtype is None else arr.astype(dtype)
    else:
        arr = np.asarray(d if d is not None else [])
    return arr if dtype is None else arr.astype(dtype)
