"""Numpy arrays in JSON: a compact, exact form for the drawings a result.json carries.

`pack(a)` gives {"dtype", "shape", "zlib_base64"} (the raw bytes, zlib-compressed, base64);
`unpack(d)` reverses it, and also accepts a plain nested list (older result files).
"""

from __future__ import annotations

import base64
import zlib
from typing import Any

import numpy as np

#: The dtypes a packed array may have (anything else is refused when reading a file).
DTYPES = ("bool", "uint8", "int32", "int64", "float32", "float64")


def pack(a: Any, dtype: str | None = None) -> dict[str, Any]:
    """The JSON form of `a` (as `dtype` when given, e.g. float32 for drawings)."""
    arr = np.ascontiguousarray(np.asarray(a, dtype=dtype))
    name = arr.dtype.name
    if name not in DTYPES:
        raise ValueError(f"cannot pack arrays of dtype {name}")
    data = base64.b64encode(zlib.compress(arr.tobytes(), 1)).decode("ascii")   # level 1: 4x faster than 6 on large grids, a few % larger
    return {"dtype": name, "shape": list(arr.shape), "zlib_base64": data}


def unpack(d: Any, *, dtype: Any = None) -> np.ndarray:
    """The array of a `pack`ed dict (or of a nested list); ValueError when malformed."""
    if isinstance(d, dict):
        if d.get("dtype") not in DTYPES:
            raise ValueError(f"packed array has an unknown dtype {d.get('dtype')!r}")
        shape = tuple(int(n) for n in d["shape"])
        raw = zlib.decompress(base64.b64decode(d["zlib_base64"]))
        arr = np.frombuffer(raw, dtype=d["dtype"]).reshape(shape).copy()
    else:
        arr = np.asarray(d if d is not None else [])
    return arr if dtype is None else arr.astype(dtype)
