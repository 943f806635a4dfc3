"""Where the MJCF models and the suite TOML files are, from a wheel or a checkout.

An installed wheel carries them inside the package, as ``hacob_mj/_data/{models,tasks}``
(setup.py); they are found through ``importlib.resources``, so nothing beside the package
(a stray ``site-packages/models``, say) can shadow them. A source checkout (editable
install included) has no ``_data``: there they are the repository's top-level ``models/``
and ``tasks/``, recognised by the ``pyproject.toml`` of this project beside them.
"""
from __future__ import annotations

from importlib import resources
from pathlib import Path

_PKG = Path(__file__).resolve().parent
_PROJECT = 'name = "hacob-mj"'


def _packaged(name: str) -> Path | None:
    folder = resources.files(__package__) / "_data" / name
    # a folder on disk (MuJoCo reads files by path), not inside a zip archive
    return folder if isinstance(folder, Path) and folder.is_dir() else None


def _checkout(name: str) -> Path | None:
    root = _PKG.parent
    pyproject = root / "pyproject.toml"
    if pyproject.is_file() and _PROJECT in pyproject.read_text(errors="replace") and (root / name).is_dir():
        return root / name
    return None


def _data_dir(name: str) -> Path:
    folder = _packaged(name) or _checkout(name)
    if folder is None:
        raise FileNotFoundError(
            f"cannot find the '{name}' folder: looked in the package's data ({_PKG / '_data' / name}, "
            f"an installed wheel) and beside a hacob-mj pyproject.toml ({_PKG.parent / name}, a checkout)")
    return folder


def models_dir() -> Path:
    return _data_dir("models")


def tasks_dir() -> Path:
    return _data_dir("tasks")


def model_path(filename: str) -> Path:
    path = models_dir() / filename
    if not path.is_file():
        raise FileNotFoundError(f"no model file {filename!r} in {models_dir()}")
    return path
