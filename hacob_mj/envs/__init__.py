"""The registry of worlds: ``envs.load(name)``, and of their dm_control tasks:
``envs.dm_env(name)``.

A world registers a factory (which may import MuJoCo lazily) and a spec factory (plain
data, no simulator) so that the measures can read a world's layout cheaply. A MuJoCo
world may also register a dm_control task factory: the same model and rules stepped one
control step at a time, for reinforcement learning.

A world from outside the package is named by import path instead, ``package.module:name``
(``load("mylab.worlds:make_world")``, or ``world = "..."`` in a suite): ``name`` is a
callable (a function or a World class) that returns a World. It may carry ``spec``, a
WorldSpec or a function returning one, so that the measures read the world's layout
without building it. The world's spec takes the import path as its name: trial files then
name their world in a way every process can find again (worker processes, Ray tasks,
``analyze`` later). A world ``register``-ed at run time is known only to the process that
registered it, so suites that run in worker processes refuse it (``portable``).
"""
from __future__ import annotations

import dataclasses
import importlib
from typing import Callable

from ..dmp import DEFAULT_DMP, DMP_SETS
from ..imports import is_reference, resolve
from .base import World
from .spec import WorldSpec

_WORLDS: dict[str, tuple[Callable[..., World], Callable[[], WorldSpec], str]] = {}
_IMPORTED: dict[str, tuple[Callable[..., World], Callable[[], WorldSpec], str]] = {}


def register(name: str, factory: Callable[..., World], spec: Callable[[], WorldSpec],
             description: str = "") -> None:
    _WORLDS[name] = (factory, spec, description)


def names() -> list[str]:
    return sorted(_WORLDS)


def describe() -> dict[str, str]:
    return {name: _WORLDS[name][2] for name in names()}


def _entry(name: str):
    if name in _WORLDS:
        return _WORLDS[name]
    if is_reference(name):
        if name not in _IMPORTED:
            _IMPORTED[name] = _imported(name)
        return _IMPORTED[name]
    raise KeyError(f"unknown world {name!r}; known worlds: {', '.join(names())} "
                   "(or a factory by import path, 'package.module:name')")


def _imported(ref: str):
    """Factory and spec of the world that import path ``ref`` names (named ``ref``)."""
    factory = resolve(ref, "world")
    if not callable(factory):
        raise ValueError(f"world {ref!r} must name a callable that returns a World; got {type(factory).__name__}")

    def build(**kwargs) -> World:
        world = factory(**kwargs)
        if not isinstance(getattr(world, "spec", None), WorldSpec) or not callable(getattr(world, "execute", None)):
            raise ValueError(f"world {ref!r} returned a {type(world).__name__}, not a World "
                             "(a spec and execute/execute_batch)")
        if world.spec.name != ref:
            world.spec = dataclasses.replace(world.spec, name=ref)
        return world

    cached: list[WorldSpec] = []

    def build_spec() -> WorldSpec:
        if not cached:
            given = getattr(factory, "spec", None)
            given = given() if callable(given) else given
            cached.append(dataclasses.replace(given, name=ref) if isinstance(given, WorldSpec) else build().spec)
        return cached[0]
    return build, build_spec, f"imported from {ref}"


def portable(name: str) -> bool:
    """Whether a fresh process (a suite's worker, a Ray task) knows the world ``name``: a
    world of this package or one named by import path, not one registered at run time."""
    return name in _BUILTIN or is_reference(name)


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
        return planar_spec(name, fixed.get("dmp", DEFAULT_DMP))
    return build, build_spec


def _arm3d(name: str, dmp: str):
    def build(**kwargs):
        from .arm3d_mujoco import MujocoArm3DWorld
        return MujocoArm3DWorld(name=name, dmp=dmp, **kwargs)

    def build_spec():
        from .arm3d_spec import arm3d_spec
        return arm3d_spec(name, dmp)
    return build, build_spec


def dmp_world_name(base: str, dmp: str) -> str:
    """The registered name of world ``base`` driven by DMP set ``dmp``: ``base`` itself for
    the default set, ``base_<set>`` for another (``planar_tools_kinematic_pydmps2014``)."""
    return base if dmp == DEFAULT_DMP else f"{base}_{dmp}"


# every built-in world, in each DMP set (docs/model.md#motor-commands); the default set
# keeps the plain name
for _set in DMP_SETS:
    for _name, _module, _cls, _fixed, _what in (
        ("planar_tools", "planar_mujoco", "MujocoPlanarWorld", {},
         "the paper's 2D world in MuJoCo (3-joint arm + gripper, 2 sticks, ball, 10 boxes)"),
        ("planar_tools_kinematic", "kinematic", "KinematicPlanarWorld", {},
         "the same world as the paper's exact kinematic rules (fast, the fidelity oracle)"),
        ("planar_tools_kinematic_unclipped", "kinematic", "KinematicPlanarWorld", {"clip_commands": False},
         "planar_tools_kinematic without clipping the DMP commands to [-1, 1] (docs/authors-data.md)"),
        ("planar_tools_contact", "planar_contact", "MujocoContactWorld", {},
         "planar_tools with tool use through contact: the sticks push a damped ball, no magnets (docs/contact.md)"),
    ):
        _full = dmp_world_name(_name, _set)
        register(_full, *_planar(_full, _module, _cls, dmp=_set, **_fixed), _what)
    _full = dmp_world_name("arm3d_tools", _set)
    register(_full, *_arm3d(_full, _set),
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

_BUILTIN = frozenset(_WORLDS)     # registered by this package: every process has them

__all__ = ["World", "WorldSpec", "dmp_world_name", "load", "names", "spec", "register", "describe", "portable",
           "dm_env", "dm_env_names", "describe_dm_envs", "register_dm_env"]
