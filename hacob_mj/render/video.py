"""Write frames as PNG, GIF or MP4 with imageio (MP4 through the ffmpeg that the
imageio-ffmpeg wheel ships), atomically: a reader never sees half a file."""
from __future__ import annotations

import os
from pathlib import Path

import numpy as np

from ..fileio import write_atomic

VIDEO_SUFFIXES = (".gif", ".mp4")
IMAGE_SUFFIXES = (".png",)


def _check_frames(frames: np.ndarray, ndim: int) -> np.ndarray:
    frames = np.asarray(frames)
    if frames.ndim != ndim or frames.shape[-1] != 3 or frames.dtype != np.uint8:
        shape = "(H, W, 3)" if ndim == 3 else "(n, H, W, 3)"
        raise ValueError(f"expected {shape} uint8 pixels; got {frames.shape} {frames.dtype}")
    return frames


def encode_video(frames: np.ndarray, suffix: str, fps: float) -> bytes:
    """The bytes of a ``.gif`` or ``.mp4`` holding ``frames`` (n, H, W, 3) at ``fps``."""
    import imageio.v3 as iio

    frames = _check_frames(frames, 4)
    if not (np.isfinite(fps) and 0 < fps <= 100):
        raise ValueError(f"fps must be in (0, 100]; got {fps}")
    suffix = suffix.lower()
    if suffix == ".gif":
        # GIF delays are whole centiseconds; loop=0 repeats forever
        return iio.imwrite("<bytes>", frames, extension=".gif", plugin="pillow",
                           duration=round(1000.0 / fps), loop=0)
    if suffix == ".mp4":
        h, w = frames.shape[1:3]
        if h % 2 or w % 2:
            raise ValueError(f"an .mp4 (H.264, yuv420p) needs an even width and height; got {w}x{h}")
        return iio.imwrite("<bytes>", frames, extension=".mp4", plugin="FFMPEG", fps=fps,
                           codec="libx264", pixelformat="yuv420p", macro_block_size=2,
                           ffmpeg_log_level="error")
    raise ValueError(f"unknown video format {suffix!r}; use one of {', '.join(VIDEO_SUFFIXES)}")


def _write(path, data: bytes) -> Path:
    return write_atomic(path, lambda fh: fh.write(data))   # with the umask's mode


def write_video(path: str | os.PathLike, frames: np.ndarray, fps: float = 25.0) -> Path:
    return _write(path, encode_video(frames, Path(path).suffix, fps))


def write_png(path: str | os.PathLike, image: np.ndarray) -> Path:
    import imageio.v3 as iio

    if Path(path).suffix.lower() != ".png":
        raise ValueError(f"{path}: a still image is written as .png")
    return _write(path, iio.imwrite("<bytes>", _check_frames(image, 3), extension=".png", plugin="pillow"))
