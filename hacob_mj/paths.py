"""Where the MJCF models and the suite TOML files are, from a checkout or a wheel.

In a source checkout (editable install included) they are the repository's top-level
``models/`` and ``tasks/`` folders; an installed wheel carries copies under
``hacob_mj/_data/``.
"""
from __future__ import annotations

from pathlib import Path

_PKG = Path(__file__).resolve().parent


def _data_dir(name: str) -> Path:
    for candidate in (_PKG.parent / name, _PKG / "_data" / name):
        if candidate.is_dir():
            return candidate
    raise FileNotFoundError(
        f"cannot find the '{name}' folder: looked in {_PKG.parent / name} (source checkout) "
        f"and {_PKG / '_data' / name} (installed wheel)"
    )


def models_dir() -> Path:
    return _data_dir("models")


def tasks_dir() -> Path:
    return _data_dir("tasks")


def model_path(filename: str) -> Path:
    path = models_dir() / filename
    if not path.is_file():
        raise FileNotFoundError(f"no model file {filename!r} in {models_dir()}")
    return path
