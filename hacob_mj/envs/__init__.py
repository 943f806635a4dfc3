"""The registry of worlds: ``envs.load(name)``.

A world registers a factory (which may import MuJoCo lazily) and a spec factory (plain
data, no simulator) so that the measures can read a world's layout cheaply.
"""
from __future__ import annotations

import importlib
from typing import Callable

from .base import World
from .spec import WorldSpec

_WORLDS: dict[str, tuple[Callable[..., World], Callable[[], WorldSpec], str]] = {}


def register(name: str, factory: Callable[..., World], spec: Callable[[], WorldSpec],
             description: str = "") -> None:
    _WORLDS[name] = (factory, spec, description)


def names() -> list[str]:
    return sorted(_WORLDS)


def describe() -> dict[str, str]:
    return {name: _WORLDS[name][2] for name in names()}


def _entry(name: str):
    if name not in _WORLDS:
        raise KeyError(f"unknown world {name!r}; known worlds: {', '.join(names())}")
    return _WORLDS[name]


def load(name: str, **kwargs) -> World:
    """Build the world registered as ``name`` (an error lists the known names)."""
    return _entry(name)[0](**kwargs)


def spec(name: str) -> WorldSpec:
    """The world's spec without building the world (no simulator is loaded)."""
    return _entry(name)[1]()


def _planar(name: str, module: str, cls: str, **fixed):
    """Factory and spec of a planar world registered as ``name`` (its spec carries it)."""
    def build(**kwargs):
        world_cls = getattr(importlib.import_module(f"{__name__}.{module}"), cls)
        return world_cls(name=name, **fixed, **kwargs)

    def build_spec():
        from .planar_spec import planar_spec
        return planar_spec(name)
    return build, build_spec


for _name, _module, _cls, _fixed, _what in (
    ("planar_tools", "planar_mujoco", "MujocoPlanarWorld", {},
     "the paper's 2D world in MuJoCo (3-joint arm + gripper, 2 sticks, ball, 10 boxes)"),
    ("planar_tools_kinematic", "kinematic", "KinematicPlanarWorld", {},
     "the same world as the paper's exact kinematic rules (fast, the fidelity oracle)"),
    ("planar_tools_kinematic_unclipped", "kinematic", "KinematicPlanarWorld", {"clip_commands": False},
     "planar_tools_kinematic without clipping the DMP commands to [-1, 1] (docs/authors-data.md)"),
):
    register(_name, *_planar(_name, _module, _cls, **_fixed), _what)


def _arm3d(**kwargs):
    from .arm3d_mujoco import MujocoArm3DWorld
    return MujocoArm3DWorld(**kwargs)


def _arm3d_spec():
    from .arm3d_spec import arm3d_spec
    return arm3d_spec("arm3d_tools")


register("arm3d_tools", _arm3d, _arm3d_spec,
         "the same experiment in 3D (yaw + 3 pitch joints + gripper on a table, 2 sticks, ball, 10 boxes)")

__all__ = ["World", "WorldSpec", "load", "names", "spec", "register", "describe"]
