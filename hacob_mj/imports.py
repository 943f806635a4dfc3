"""Code named by import path, ``package.module:name``.

This is how a suite names a world or a condition that lives outside hacob_mj: worker
processes and Ray tasks start afresh, so a world registered at run time in the parent
(``envs.register``) is unknown to them, while a module they can import is not. The module
must be importable where the trials run: installed, or on PYTHONPATH.
"""
from __future__ import annotations

import importlib
import re

_REF = re.compile(r"^[A-Za-z_][\w.]*:[A-Za-z_][\w.]*$")


def is_reference(name) -> bool:
    """Whether ``name`` is an import path ('package.module:name') rather than a plain name."""
    return isinstance(name, str) and ":" in name


def resolve(ref: str, what: str):
    """The object ``ref`` names. ValueError for a malformed path; KeyError naming the module
    that cannot be imported (missing, or failing on import: its error is in the message,
    as for curiosity rules, ``agent.strategies``) or the attribute it lacks."""
    if not isinstance(ref, str) or not _REF.match(ref):
        raise ValueError(f"{what} {ref!r}: expected an import path 'package.module:name'")
    module, _, attr = ref.partition(":")
    try:
        obj = importlib.import_module(module)
    except Exception as err:               # the user's module: missing, or failing on import
        raise KeyError(f"{what} {ref!r}: cannot import {module!r} ({type(err).__name__}: {err}); "
                       "is it installed, or its folder on PYTHONPATH?") from err
    for part in attr.split("."):
        if not hasattr(obj, part):
            raise KeyError(f"{what} {ref!r}: {module!r} has no {attr!r}")
        obj = getattr(obj, part)
    return obj
