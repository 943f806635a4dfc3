"""The registry of worlds: ``envs.load(name)``, and of their dm_control tasks:
``envs.dm_env(name)``.

A world registers a factory (which may import MuJoCo lazily) and a spec factory (plain
data, no simulator) so that the measures can read a world's layout cheaply. A MuJoCo
world may also register a dm_control task factory: the same model and rules stepped one
control step at a time, for reinforcement learning.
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


# ---------------------------------------------------------------- dm_control tasks
_DM_ENVS: dict[str, tuple[Callable[..., object], str]] = {}


def register_dm_env(name: str, factory: Callable[..., object], description: str = "") -> None:
    """Register ``factory(**kwargs)`` -> ``dm_control.rl.control.Environment`` as the task
    of world ``name``."""
    _DM_ENVS[name] = (factory, description)


def dm_env_names() -> list[str]:
    return sorted(_DM_ENVS)


def describe_dm_envs() -> dict[str, str]:
    return {name: _DM_ENVS[name][1] for name in dm_env_names()}


def dm_env(name: str, **kwargs):
    """The dm_control ``Environment`` of world ``name``: 50 control steps of per-step
    commands, same MJCF and rules as ``load(name)`` (an error lists the known tasks)."""
    if name not in _DM_ENVS:
        raise KeyError(f"no dm_control task for world {name!r}; worlds with one: {', '.join(dm_env_names())}")
    return _DM_ENVS[name][0](**kwargs)


def _task(module: str):
    def build(**kwargs):
        return importlib.import_module(f"{__name__}.{module}").make_environment(**kwargs)
    return build


register_dm_env("planar_tools", _task("planar_task"),
                "4 commands per step (3 joint targets + gripper), 50 steps; observes joints, hand, sticks, ball")
register_dm_env("arm3d_tools", _task("arm3d_task"),
                "5 commands per step (yaw + 3 pitch targets + gripper), 50 steps; observes joints, hand, sticks, ball")

__all__ = ["World", "WorldSpec", "load", "names", "spec", "register", "describe",
           "dm_env", "dm_env_names", "describe_dm_envs", "register_dm_env"]
