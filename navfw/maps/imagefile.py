"""Reading map images (PGM, PNG, ...) with Pillow into plain channel arrays.

Shared by the ROS map world and the plain image world; Pillow is imported only when an
image is actually read, so listing plugins stays light.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from navfw.errors import BadInput


def check_image(path: Path, what: str, max_cells: int | None = None) -> tuple[int, int]:
    """(width, height) of the image at `path`, reading only its header; BadInput if unusable
    or larger than `max_cells` pixels (checked before any pixel is decoded)."""
    from PIL import Image, UnidentifiedImageError

    from navfw.limits import check_cells

    _check_image_file(path, what)
    try:
        with _pixel_limit(max_cells):
            with Image.open(path) as img:
                size = img.size
    except Image.DecompressionBombError:
        size = _header_size(path)
    except (UnidentifiedImageError, OSError) as exc:
        raise BadInput(f"{what}: {str(path)!r} is not a readable image ({exc})") from None
    check_cells(size[0], size[1], max_cells, f"{what}: image {str(path)!r}")
    return size


def _check_image_file(path: Path, what: str) -> None:
    """A missing image, a directory and a device or FIFO each get their own message."""
    from navfw.files import check_regular_file

    check_regular_file(path, f"{what}: image")


class _pixel_limit:
    """Pillow's decompression-bomb limit set to navfw's cell limit while reading (navfw's own
    check gives the message; Pillow's default would refuse maps the user allowed)."""

    def __init__(self, max_cells: int | None) -> None:
        from navfw.limits import DEFAULT_MAX_CELLS

        self.limit = DEFAULT_MAX_CELLS if max_cells is None else int(max_cells)

    def __enter__(self) -> None:
        from PIL import Image

        self.saved = Image.MAX_IMAGE_PIXELS
        Image.MAX_IMAGE_PIXELS = max(self.limit, 1) // 2 + 1   # Pillow errors above twice this

    def __exit__(self, *exc: object) -> None:
        from PIL import Image

        Image.MAX_IMAGE_PIXELS = self.saved


def _header_size(path: Path) -> tuple[int, int]:
    """(width, height) from the header alone, with Pillow's bomb check off (nothing decoded)."""
    from PIL import Image

    saved = Image.MAX_IMAGE_PIXELS
    Image.MAX_IMAGE_PIXELS = None
    try:
        with Image.open(path) as img:
            return img.size
    finally:
        Image.MAX_IMAGE_PIXELS = saved


def read_channels(path: Path, what: str, max_cells: int | None = None) -> tuple[np.ndarray, bool]:
    """The pixels as an (H, W, C) uint8 array, row 0 = top of the image, and whether the
    last channel is alpha. Grey images give C=1 (2 with alpha), colour C=3 (4 with alpha);
    palette images are expanded, 16-bit grey is reduced to its high byte."""
    from PIL import Image, UnidentifiedImageError

    check_image(path, what, max_cells)
    try:
        with _pixel_limit(max_cells), Image.open(path) as img:
            img.load()
            mode = img.mode
            if mode == "P":
                img = img.convert("RGBA" if "transparency" in img.info else "RGB")
            elif mode == "PA":
                img = img.convert("RGBA")
            elif mode == "1":
                img = img.convert("L")
            elif mode in ("I;16", "I;16B", "I;16L", "I"):
                wide = np.asarray(img, dtype=np.uint32)
                scale = 257.0 if wide.max(initial=0) > 255 or mode.startswith("I;16") else 1.0
                grey = np.clip(np.floor(wide / scale), 0, 255).astype(np.uint8)
                return grey[:, :, None], False
            elif mode not in ("L", "LA", "RGB", "RGBA"):
                img = img.convert("RGB")
            pixels = np.asarray(img, dtype=np.uint8)
            has_alpha = img.mode in ("LA", "RGBA")
    except (UnidentifiedImageError, OSError) as exc:
        raise BadInput(f"{what}: {str(path)!r} is not a readable image ({exc})") from None
    if pixels.ndim == 2:
        pixels = pixels[:, :, None]
    if pixels.shape[0] == 0 or pixels.shape[1] == 0:
        raise BadInput(f"{what}: image {str(path)!r} is empty")
    return pixels, has_alpha
