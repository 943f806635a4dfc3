"""The registry of worlds: one ``WorldEntry`` per world gives the world, its spec, its
dm_control task and its Gymnasium ids (docs/extending.md#adding-a-world).

Each shipped world's module in ``envs.worlds`` declares its entry and ``envs`` adds them
all, once; ``add`` adds one of a user's (docs/extending.md#a-planar-world-variant-one-module-plus-its-mjcf).
An entry is registered in every DMP set (docs/model.md#motor-commands): as its name for
the default set and as ``name_<set>`` for the others (``dmp_world_name``). Its dm_control
task and its Gymnasium ids go by its name alone: a task takes per-step commands, which no
DMP makes. Nothing here loads a simulator: an entry names its world and its task by
import path ('package.module:name'), imported when first built, so ``names``, ``spec``,
``describe`` and ``tagged`` import no MuJoCo.

A world from outside the package may also be named by import path instead of a name
(``load("mylab.worlds:make_world")``, or ``world = "..."`` in a suite): the path names a
callable (a function or a World class) that returns a World, or a ``WorldEntry`` (built
in the default DMP set). A callable may carry ``spec``, a WorldSpec or a function
returning one, so that the measures read the world's layout without building it. The
world's spec takes the import path as its name: trial files then name their world in a
way every process can find again (worker processes, Ray tasks, ``analyze`` later). A
world added at run time (``add``, ``register``) is known only to the process that added
it, so suites that run in worker processes refuse it (``portable``).
"""
from __future__ import annotations

import dataclasses
import re
from dataclasses import dataclass, field
from functools import partial
from pathlib import Path
from typing import Any, Callable, Mapping

from ..dmp import DEFAULT_DMP, DMP_SETS
from ..imports import is_reference, resolve
from ..paths import model_path
from .base import World
from .spec import WorldSpec, check_revision

# the tags an entry may carry (``tagged``): what kind of world it is
TAGS = {
    "planar": "the paper's 2-D world, an arm in the plane (docs/model.md#the-world)",
    "3d": "the experiment with an arm that moves in three dimensions (docs/arm3d.md)",
    "mujoco": "simulated in MuJoCo, from an MJCF",
    "kinematic": "the paper's exact kinematic rules, no simulator",
    "magnets": "a stick's magnet catches the ball",
    "contact": "the sticks push the ball by contact, no magnets (docs/contact.md)",
}
# the kinds of Gymnasium environment (hacob_mj.gym): what one step of it is
GYM_KINDS = {
    "episode": "one whole episode of the world (hacob_mj.gym.episode_env)",
    "steps": "one control step of its dm_control task (hacob_mj.gym.steps_env)",
}
_NAME = re.compile(r"^[A-Za-z_][\w-]*$")
_GYM_ID = re.compile(r"^(?:[\w:.-]+/)?[\w:.-]+-v\d+$")      # Gymnasium's 'namespace/Name-vN'
_GIVEN = ("spec", "xml_path")                            # what an entry gives its world itself


@dataclass(frozen=True)
class GymEnv:
    """A Gymnasium id of a world: one step of it is what ``kind`` says (``GYM_KINDS``)."""

    id: str
    kind: str
    description: str = ""

    def __post_init__(self):
        if not isinstance(self.id, str) or not _GYM_ID.match(self.id):
            raise ValueError(f"Gymnasium id {self.id!r}: expected 'namespace/Name-vN'")
        if self.kind not in GYM_KINDS:
            raise ValueError(f"Gymnasium id {self.id!r}: unknown kind {self.kind!r}; kinds: {', '.join(GYM_KINDS)}")


def _is_factory(value) -> bool:
    return callable(value) or (isinstance(value, str) and is_reference(value))


@dataclass(frozen=True)
class WorldEntry:
    """One world, registered once.

    - ``spec``: ``spec(name, dmp)`` returns its WorldSpec, plain data (or an import path):
      the world named ``name`` (``name_<set>`` in another DMP set), driven by DMP set ``dmp``;
    - ``world``: ``world(spec=, xml_path=, **options, **kwargs)`` returns the World of that
      spec (``xml_path`` only with an ``mjcf``), or the import path of such a callable;
    - ``tags``: from ``TAGS``;
    - ``mjcf``: its MuJoCo model: a ``str`` without a folder names a file of the package's
      models/ (``"planar_tools.xml"``), anything else (a Path, a str with a folder) is a
      path, made absolute here; the world and the task get it as ``xml_path``;
    - ``options``: keyword arguments its world always gets (the unclipped kinematic world's
      ``clip_commands=False``);
    - ``dm_task``: ``dm_task(spec=, xml_path=, **kwargs)`` returns its
      ``dm_control.rl.control.Environment`` on its spec (the default set's), or an import
      path; None: no task;
    - ``gym``: its Gymnasium ids; a "steps" one needs the dm_control task;
    - ``revision``: its physics' and rules' version (``WorldSpec.revision``), raised with any
      change that changes an outcome's bytes (docs/extending.md#changing-a-world).
    """

    name: str
    description: str
    tags: tuple[str, ...]
    world: Callable[..., World] | str
    spec: Callable[[str, str], WorldSpec] | str
    mjcf: str | Path | None = None
    options: Mapping[str, Any] = field(default_factory=dict)
    dm_task: Callable[..., Any] | str | None = None
    dm_task_description: str = ""
    gym: tuple[GymEnv, ...] = ()
    revision: int = 1

    def __post_init__(self):
        if not isinstance(self.name, str) or not _NAME.match(self.name):
            raise ValueError(f"a world's name must be letters, digits, '_' or '-' (a ':' makes an import "
                             f"path); got {self.name!r}")
        where = f"world {self.name!r}"
        check_revision(self.revision, where)
        object.__setattr__(self, "tags", tuple(self.tags))
        unknown = [t for t in self.tags if t not in TAGS]
        if unknown:
            raise ValueError(f"{where}: unknown tag {unknown[0]!r}; tags: {', '.join(TAGS)}")
        if len(set(self.tags)) != len(self.tags):
            raise ValueError(f"{where}: a tag given twice in {self.tags}")
        for what in ("world", "spec") + (("dm_task",) if self.dm_task is not None else ()):
            if not _is_factory(getattr(self, what)):
                raise ValueError(f"{where}: {what} must be a callable or its import path 'package.module:name'; "
                                 f"got {getattr(self, what)!r}")
        fixed = [k for k in self.options if k in _GIVEN]
        if fixed:
            raise ValueError(f"{where}: options may not set {fixed[0]!r}: the entry gives it")
        object.__setattr__(self, "options", dict(self.options))
        if self.mjcf is not None and not _bare(self.mjcf):
            object.__setattr__(self, "mjcf", Path(self.mjcf).absolute())
        object.__setattr__(self, "gym", tuple(self.gym))
        strays = [g for g in self.gym if not isinstance(g, GymEnv)]
        if strays:
            raise ValueError(f"{where}: gym takes GymEnv values; got {strays[0]!r}")
        ids = [g.id for g in self.gym]
        for g in self.gym:
            if ids.count(g.id) > 1:
                raise ValueError(f"{where}: Gymnasium id {g.id!r} given twice")
            if g.kind == "steps" and self.dm_task is None:
                raise ValueError(f"{where}: Gymnasium id {g.id!r} steps through a dm_control task, "
                                 "and the entry has none (dm_task)")

    def model_file(self) -> Path | None:
        """The MJCF's path (None for a world without one); FileNotFoundError naming the
        world and the file if there is none."""
        if self.mjcf is None:
            return None
        if _bare(self.mjcf):
            try:
                return model_path(self.mjcf)
            except FileNotFoundError as err:
                raise FileNotFoundError(f"world {self.name!r}: its MJCF: {err}") from None
        if not self.mjcf.is_file():
            raise FileNotFoundError(f"world {self.name!r}: its MJCF {self.mjcf} does not exist")
        return self.mjcf

    def build(self, name: str | None = None, dmp: str = DEFAULT_DMP, **kwargs) -> World:
        """The world, its spec named ``name`` (the entry's by default), driven by DMP set ``dmp``."""
        fixed = [k for k in kwargs if k in self.options]
        if fixed:
            raise TypeError(f"world {self.name!r} fixes {fixed[0]!r}")
        given = {"xml_path": self.model_file()} if self.mjcf is not None else {}
        given.update(kwargs)
        factory = _factory(self.world, f"world {self.name!r}")
        return factory(spec=self.build_spec(name, dmp), **self.options, **given)

    def build_spec(self, name: str | None = None, dmp: str = DEFAULT_DMP) -> WorldSpec:
        spec = _factory(self.spec, f"world {self.name!r}: spec")(name or self.name, dmp)
        return spec if self.revision == spec.revision else dataclasses.replace(spec, revision=self.revision)

    def environment(self, **kwargs):
        """Its dm_control ``Environment`` (keyword arguments go to the task's factory)."""
        if self.dm_task is None:
            raise KeyError(f"world {self.name!r} has no dm_control task")
        given = {"xml_path": self.model_file()} if self.mjcf is not None else {}
        given.update(kwargs)
        return _factory(self.dm_task, f"world {self.name!r}: dm_task")(spec=self.build_spec(), **given)


def _bare(mjcf) -> bool:
    """A file name of the package's models/: a str with no folder in it."""
    return isinstance(mjcf, str) and "/" not in mjcf and "\\" not in mjcf


def _factory(value, what: str):
    return resolve(value, what) if isinstance(value, str) else value


def _origin(value):
    """What makes two factories the same (a module or a cell run twice): the import path,
    or a callable's module and qualified name."""
    if value is None or isinstance(value, str):
        return value
    return getattr(value, "__module__", ""), getattr(value, "__qualname__", repr(value))


def _same(a: WorldEntry, b: WorldEntry) -> bool:
    """Whether ``b`` is ``a`` again (the same module imported or run twice)."""
    keys = lambda e: (e.name, e.description, e.tags, _origin(e.world), _origin(e.spec), str(e.mjcf),
                      repr(sorted(e.options.items())), _origin(e.dm_task), e.dm_task_description, e.gym,
                      e.revision)
    return keys(a) == keys(b)


@dataclass(frozen=True)
class _World:
    """A registered name: how to build the world and its spec, and the entry it comes from
    (None for one given to ``register``)."""

    build: Callable[..., World]
    spec: Callable[[], WorldSpec]
    description: str
    entry: WorldEntry | None = None


_WORLDS: dict[str, _World] = {}
_ENTRIES: dict[str, WorldEntry] = {}          # name -> entry, in the order added
_IMPORTED: dict[str, _World] = {}
_BUILTIN: set[str] = set()
_LISTENERS: list[Callable[[WorldEntry], None]] = []


def dmp_world_name(base: str, dmp: str) -> str:
    """The registered name of world ``base`` driven by DMP set ``dmp``: ``base`` itself for
    the default set, ``base_<set>`` for another (``planar_tools_kinematic_pydmps2014``)."""
    return base if dmp == DEFAULT_DMP else f"{base}_{dmp}"


def split_dmp_world_name(name: str) -> tuple[str, str]:
    """``dmp_world_name`` backwards: (the world's name without its DMP set's suffix, the
    set); a name without a set's suffix is the default set's."""
    for dmp in DMP_SETS:
        if dmp != DEFAULT_DMP and name.endswith(f"_{dmp}"):
            return name[:-len(dmp) - 1], dmp
    return name, DEFAULT_DMP


def _free(name: str, replacing: WorldEntry | None = None) -> None:
    """ValueError unless ``name`` is free (or ``replacing``'s)."""
    taken = _WORLDS.get(name)
    if taken is not None and (replacing is None or taken.entry is not replacing):
        raise ValueError(f"world {name!r} is already registered ({taken.description}); choose another name")


def add(entry: WorldEntry) -> WorldEntry:
    """Register ``entry`` in every DMP set, its dm_control task and its Gymnasium ids, and
    return it. Adding the same entry again (its module imported twice) replaces it; a
    name or Gymnasium id that another world holds is refused, as is a missing MJCF."""
    if not isinstance(entry, WorldEntry):
        raise TypeError(f"add takes a WorldEntry; got {type(entry).__name__}")
    old = _ENTRIES.get(entry.name)
    again = old if old is not None and _same(old, entry) else None
    names = {dmp_world_name(entry.name, dmp): dmp for dmp in DMP_SETS}
    for name in names:
        _free(name, again)
    for other in _ENTRIES.values():
        clash = {g.id for g in entry.gym} & {g.id for g in other.gym}
        if clash and other is not again:
            raise ValueError(f"world {entry.name!r}: Gymnasium id {sorted(clash)[0]!r} is world {other.name!r}'s")
    entry.model_file()
    for name, dmp in names.items():
        _WORLDS[name] = _World(partial(entry.build, name, dmp), partial(entry.build_spec, name, dmp),
                               entry.description, entry)
    _ENTRIES.pop(entry.name, None)
    _ENTRIES[entry.name] = entry
    for listener in _LISTENERS:
        listener(entry)
    return entry


def add_builtins(entries) -> frozenset[str]:
    """Add the package's own entries: every process knows them (``portable``). Returns
    every name registered so."""
    for entry in entries:
        add(entry)
        _BUILTIN.update(dmp_world_name(entry.name, dmp) for dmp in DMP_SETS)
    return frozenset(_BUILTIN)


def register(name: str, factory: Callable[..., World], spec: Callable[[], WorldSpec],
             description: str = "") -> None:
    """Register ``factory(**kwargs)`` -> World as ``name``, with ``spec()`` -> its WorldSpec:
    one name, no DMP sets, task or tags (an entry, ``add``, has them). The same factory
    again replaces it; a name another world holds is refused."""
    if not isinstance(name, str) or not _NAME.match(name):
        raise ValueError(f"a world's name must be letters, digits, '_' or '-'; got {name!r}")
    if not callable(factory) or not callable(spec):
        raise ValueError(f"world {name!r}: factory and spec must be callables")
    taken = _WORLDS.get(name)
    if taken is not None and (taken.entry is not None or _origin(taken.build) != _origin(factory)):
        raise ValueError(f"world {name!r} is already registered ({taken.description}); choose another name")
    _WORLDS[name] = _World(factory, spec, description)


def on_add(listener: Callable[[WorldEntry], None]) -> None:
    """Call ``listener(entry)`` for every entry added so far and for each added later
    (``hacob_mj.gym`` registers their Gymnasium ids so)."""
    _LISTENERS.append(listener)
    for entry in list(_ENTRIES.values()):
        listener(entry)


def names() -> list[str]:
    return sorted(_WORLDS)


def describe() -> dict[str, str]:
    return {name: _WORLDS[name].description for name in names()}


def entries() -> tuple[WorldEntry, ...]:
    """Every entry, in the order added (the package's first)."""
    return tuple(_ENTRIES.values())


def entry(name: str) -> WorldEntry:
    """The entry that registered world ``name`` (any of its DMP sets)."""
    found = _registered(name).entry
    if found is None:
        raise KeyError(f"world {name!r} was registered without an entry (envs.register)")
    return found


def tags(name: str) -> tuple[str, ...]:
    """The tags of world ``name`` (none for one registered without an entry)."""
    found = _registered(name).entry
    return found.tags if found is not None else ()


def tagged(*wanted: str) -> list[str]:
    """The registered worlds that carry every tag in ``wanted`` (each DMP set's name)."""
    if not wanted:
        raise ValueError(f"tagged takes one tag or more; tags: {', '.join(TAGS)}")
    unknown = [t for t in wanted if t not in TAGS]
    if unknown:
        raise ValueError(f"unknown tag {unknown[0]!r}; tags: {', '.join(TAGS)}")
    return [name for name in names() if set(wanted) <= set(tags(name))]


def _registered(name: str) -> _World:
    if name in _WORLDS:
        return _WORLDS[name]
    if is_reference(name):
        if name not in _IMPORTED:
            _IMPORTED[name] = _imported(name)
        return _IMPORTED[name]
    raise KeyError(f"unknown world {name!r}; known worlds: {', '.join(names())} "
                   "(or a factory by import path, 'package.module:name')")


def _imported(ref: str) -> _World:
    """How to build the world that import path ``ref`` names, and its spec (named ``ref``)."""
    factory = resolve(ref, "world")
    if isinstance(factory, WorldEntry):
        found = factory
        return _World(partial(found.build, ref), partial(found.build_spec, ref), found.description, found)
    if not callable(factory):
        raise ValueError(f"world {ref!r} must name a callable that returns a World, or a WorldEntry; "
                         f"got {type(factory).__name__}")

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
    return _World(build, build_spec, f"imported from {ref}")


def portable(name: str) -> bool:
    """Whether a fresh process (a suite's worker, a Ray task) knows the world ``name``: a
    world of this package or one named by import path, not one added at run time."""
    return name in _BUILTIN or is_reference(name)


def load(name: str, **kwargs) -> World:
    """Build the world registered as ``name`` (an error lists the known names)."""
    return _registered(name).build(**kwargs)


def spec(name: str) -> WorldSpec:
    """The world's spec without building the world (no simulator is loaded)."""
    return _registered(name).spec()


# ---------------------------------------------------------------- dm_control tasks
def dm_env_names() -> list[str]:
    """The worlds with a dm_control task."""
    return sorted(e.name for e in _ENTRIES.values() if e.dm_task is not None)


def describe_dm_envs() -> dict[str, str]:
    return {name: _ENTRIES[name].dm_task_description for name in dm_env_names()}


def dm_env(name: str, **kwargs):
    """The dm_control ``Environment`` of world ``name``: 50 control steps of per-step
    commands, same MJCF and rules as ``load(name)`` (an error lists the known tasks)."""
    found = _ENTRIES.get(name)
    if found is None or found.dm_task is None:
        raise KeyError(f"no dm_control task for world {name!r}; worlds with one: {', '.join(dm_env_names())}")
    return found.environment(**kwargs)
