"""The worlds: ``envs.load(name)``, their specs, dm_control tasks (``envs.dm_env(name)``)
and Gymnasium ids, each world registered once, by its ``WorldEntry`` (``registry``).

Every shipped world is one module of ``envs.worlds`` that declares its entry, and this
package adds each entry once, below, in every DMP set (docs/model.md#motor-commands). A
world's spec is plain data, built without its simulator, so that the measures read its
layout cheaply; ``names``, ``spec``, ``describe`` and ``tagged`` import no MuJoCo. A
world of one's own is one module too: its entry, given to ``envs.add``
(docs/extending.md#a-planar-world-variant-one-module-plus-its-mjcf); or one named by
import path, ``package.module:name`` (``registry`` says how).
"""
from __future__ import annotations

from .base import World
from .registry import (GYM_KINDS, TAGS, GymEnv, WorldEntry, add, add_builtins, describe, describe_dm_envs,
                       dm_env, dm_env_names, dmp_world_name, entries, entry, load, names, on_add, portable,
                       register, spec, split_dmp_world_name, tagged, tags)
from .spec import WorldSpec
from .worlds import arm3d_tools, planar_tools, planar_tools_contact, planar_tools_fast, planar_tools_kinematic

# every shipped world, once: the one list of them
BUILTIN = (planar_tools.ENTRY, planar_tools_kinematic.ENTRY, planar_tools_kinematic.UNCLIPPED,
           planar_tools_contact.ENTRY, arm3d_tools.ENTRY, planar_tools_fast.ENTRY)
_BUILTIN = add_builtins(BUILTIN)      # every name they registered: every process has them

__all__ = ["BUILTIN", "GYM_KINDS", "TAGS", "GymEnv", "World", "WorldEntry", "WorldSpec", "add", "describe",
           "describe_dm_envs", "dm_env", "dm_env_names", "dmp_world_name", "entries", "entry", "load", "names",
           "on_add", "portable", "register", "spec", "split_dmp_world_name", "tagged", "tags"]
