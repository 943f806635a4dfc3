"""A Fig. 1-style filmstrip: key frames side by side, each labelled with its step."""
from __future__ import annotations

import numpy as np

KEY_STEPS = (17, 33, 50)     # the paper's Fig. 1 (1-based steps of the 50-step movement)
GAP = 4                      # white pixels between panels


def compose(frames: np.ndarray, labels: list[str] | None = None) -> np.ndarray:
    """Panels (k, H, W, 3) uint8 -> one (H, k W + (k - 1) GAP, 3) image, labels drawn in
    each panel's top-left corner."""
    frames = np.asarray(frames)
    if frames.ndim != 4 or frames.shape[-1] != 3 or frames.dtype != np.uint8:
        raise ValueError(f"filmstrip panels must be (k, H, W, 3) uint8; got {frames.shape} {frames.dtype}")
    k, h, w, _ = frames.shape
    if labels is not None and len(labels) != k:
        raise ValueError(f"{len(labels)} labels for {k} panels")
    strip = np.full((h, k * w + (k - 1) * GAP, 3), 255, dtype=np.uint8)
    for i in range(k):
        panel = frames[i] if labels is None else _label(frames[i], labels[i])
        strip[:, i * (w + GAP): i * (w + GAP) + w] = panel
    return strip


def panel_slices(strip_width: int, k: int) -> list[slice]:
    """The column range of each of the ``k`` panels of a filmstrip ``strip_width`` wide."""
    w = (strip_width - (k - 1) * GAP) // k
    if w * k + (k - 1) * GAP != strip_width:
        raise ValueError(f"a strip {strip_width} pixels wide does not hold {k} panels")
    return [slice(i * (w + GAP), i * (w + GAP) + w) for i in range(k)]


def _label(frame: np.ndarray, text: str) -> np.ndarray:
    from PIL import Image, ImageDraw, ImageFont

    h = frame.shape[0]
    size = max(10, h // 20)
    try:
        font = ImageFont.load_default(size=size)
    except TypeError:  # pragma: no cover - Pillow < 10.1 has one fixed-size font
        font = ImageFont.load_default()
    image = Image.fromarray(frame)
    draw = ImageDraw.Draw(image)
    margin = max(2, size // 3)
    left, top, right, bottom = draw.textbbox((margin, margin), text, font=font)
    draw.rectangle((left - 2, top - 2, right + 2, bottom + 2), fill=(255, 255, 255))
    draw.text((margin, margin), text, fill=(20, 20, 20), font=font)
    return np.asarray(image)
