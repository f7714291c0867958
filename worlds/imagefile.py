"""Reading map images (PGM, PNG, ...) with Pillow into plain channel arrays.

Shared by the ROS map world and the plain image world; Pillow is imported only when an
image is actually read, so listing plugins stays light.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from navfw.errors import BadInput


def check_image(path: Path, what: str) -> tuple[int, int]:
    """(width, height) of the image at `path`, reading only its header; BadInput if unusable."""
    from PIL import Image, UnidentifiedImageError

    if not path.is_file():
        raise BadInput(f"{what}: image {str(path)!r} does not exist")
    try:
        with Image.open(path) as img:
            return img.size
    except (UnidentifiedImageError, OSError) as exc:
        raise BadInput(f"{what}: {str(path)!r} is not a readable image ({exc})") from None


def read_channels(path: Path, what: str) -> tuple[np.ndarray, bool]:
    """The pixels as an (H, W, C) uint8 array, row 0 = top of the image, and whether the
    last channel is alpha. Grey images give C=1 (2 with alpha), colour C=3 (4 with alpha);
    palette images are expanded, 16-bit grey is reduced to its high byte."""
    from PIL import Image, UnidentifiedImageError

    try:
        with Image.open(path) as img:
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
