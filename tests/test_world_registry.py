"""The world registry (hacob_mj/envs/registry.py): one entry per world gives its world in
every DMP set, its spec, its dm_control task and its Gymnasium ids; a planar variant is one
module plus its MJCF (docs/extending.md#a-planar-world-variant-one-module-plus-its-mjcf);
bad entries are refused by name; listing the worlds loads no simulator."""
import importlib
import math
import subprocess
import sys
import textwrap

import numpy as np
import pytest

from hacob_mj import envs
from hacob_mj.dmp import DMP_SETS
from hacob_mj.envs import registry
from hacob_mj.envs.planar_spec import STICKS
from hacob_mj.envs.worlds import planar_tools
from hacob_mj.paths import model_path

gym = pytest.importorskip("gymnasium")
import hacob_mj.gym  # noqa: E402 (its listener is in place before any test adds a world)

VARIANT = '''
"""planar_short_stick: planar_tools with stick 1 shortened to {length} (a test's variant)."""
import dataclasses
from pathlib import Path

from hacob_mj import envs
from hacob_mj.envs.planar_spec import planar_spec
from hacob_mj.envs.worlds import planar_tools


def spec(name, dmp):
    planar = planar_spec(name, dmp)
    (index, _), stick2 = planar.behaviour.stick
    return dataclasses.replace(planar, behaviour=dataclasses.replace(planar.behaviour,
                                                                     stick=((index, {rest_x}), stick2)))


ENTRY = envs.add(envs.WorldEntry(
    name="planar_short_stick",
    description="planar_tools with stick 1 shortened",
    tags=("planar", "mujoco", "magnets"),
    world=planar_tools.ENTRY.world,
    spec=spec,
    mjcf=Path(__file__).with_name("short_stick.xml"),
    dm_task=planar_tools.ENTRY.dm_task,
    gym=(envs.GymEnv("test_registry/ShortStick-v0", "episode", "an episode"),
         envs.GymEnv("test_registry/ShortStickSteps-v0", "steps", "a control step")),
))
'''
LENGTH = 0.45
FAR_END = "-0.42426406871192845 0.4242640687119285"      # stick 1's far end in models/planar_tools.xml


@pytest.fixture
def fresh_registry(monkeypatch):
    """The registry as it is, restored afterwards (with Gymnasium's ids of the test)."""
    monkeypatch.setattr(registry, "_WORLDS", dict(registry._WORLDS))
    monkeypatch.setattr(registry, "_ENTRIES", dict(registry._ENTRIES))
    monkeypatch.setattr(registry, "_IMPORTED", dict(registry._IMPORTED))
    monkeypatch.setattr(hacob_mj.gym, "ENVIRONMENTS", dict(hacob_mj.gym.ENVIRONMENTS))
    before = set(gym.registry)
    yield
    for env_id in set(gym.registry) - before:
        del gym.registry[env_id]


def write_variant(folder):
    """The variant module and its MJCF in ``folder``; returns stick 1's magnet at rest."""
    _, hx, hy, angle = STICKS[0]
    end = (LENGTH * math.cos(math.pi * angle), LENGTH * math.sin(math.pi * angle))
    xml = model_path("planar_tools.xml").read_text()
    assert xml.count(FAR_END) == 3
    (folder / "short_stick.xml").write_text(xml.replace(FAR_END, f"{end[0]!r} {end[1]!r}"))
    (folder / "short_stick.py").write_text(VARIANT.format(length=LENGTH, rest_x=round(hx + end[0], 2)))
    return hx + end[0], hy + end[1]


@pytest.fixture
def variant(tmp_path, monkeypatch, fresh_registry):
    magnet = write_variant(tmp_path)
    monkeypatch.syspath_prepend(str(tmp_path))
    monkeypatch.delitem(sys.modules, "short_stick", raising=False)
    module = importlib.import_module("short_stick")
    yield module, magnet
    sys.modules.pop("short_stick", None)


def test_a_variant_module_gives_world_task_and_gym_ids_from_its_one_entry(variant, motor_sets):
    module, magnet = variant
    entry = module.ENTRY
    assert envs.entry("planar_short_stick") is entry
    # the world, in every DMP set, on the variant's MJCF
    for dmp in DMP_SETS:
        name = envs.dmp_world_name("planar_short_stick", dmp)
        assert envs.entry(name) is entry and envs.spec(name).name == name and envs.spec(name).dmp == dmp
    world = envs.load("planar_short_stick")
    assert world.spec.name == "planar_short_stick" and str(world.xml_path).endswith("short_stick.xml")
    layout = world.spec.layout
    rest = world.execute(np.zeros(12))
    got = rest[layout.index("stick1_x", 0)], rest[layout.index("stick1_y", 0)]
    np.testing.assert_allclose(got, magnet, atol=1e-9)
    planar = envs.load("planar_tools").execute(np.zeros(12))
    assert abs(planar[layout.index("stick1_x", 0)] - got[0]) > 0.1               # another stick indeed
    assert world.spec.behaviour.stick[0][1] == round(magnet[0], 2) != envs.spec("planar_tools").behaviour.stick[0][1]
    # found by its tags, described, not portable by name but by import path
    assert "planar_short_stick" in envs.tagged("planar", "mujoco", "magnets")
    assert "planar_short_stick" not in envs.tagged("kinematic")
    assert envs.tags("planar_short_stick") == ("planar", "mujoco", "magnets")
    assert envs.describe()["planar_short_stick"] == "planar_tools with stick 1 shortened"
    assert not envs.portable("planar_short_stick") and envs.portable("short_stick:ENTRY")
    by_path = envs.load("short_stick:ENTRY")
    assert by_path.spec.name == "short_stick:ENTRY" and envs.spec("short_stick:ENTRY").name == "short_stick:ENTRY"
    # its dm_control task: the world's outcome, fed the commands step by step
    assert "planar_short_stick" in envs.dm_env_names()
    env = envs.dm_env("planar_short_stick")
    assert env.task.spec.name == "planar_short_stick" and env.task.spec.behaviour == world.spec.behaviour
    for label, m in motor_sets("planar_tools").items():
        env.reset()
        for command in world.commands(m):
            step = env.step(command)
        np.testing.assert_array_equal(step.observation["outcome"], world.execute(m), err_msg=label)
    # its Gymnasium ids, registered at envs.add (hacob_mj.gym was imported before)
    assert hacob_mj.gym.ENVIRONMENTS["test_registry/ShortStick-v0"][1] == {"world": "planar_short_stick"}
    m = motor_sets("planar_tools")["stick"]              # grasps stick 1, whose handle stayed where it was
    episode = gym.make("test_registry/ShortStick-v0")
    episode.reset(seed=0)
    obs, *_ = episode.step(m)
    np.testing.assert_array_equal(obs["observation"], world.execute(m))
    steps = gym.make("test_registry/ShortStickSteps-v0")
    steps.reset(seed=0)
    for command in world.commands(m):
        obs, reward, terminated, truncated, info = steps.step(command)
    assert terminated
    np.testing.assert_array_equal(info["outcome"], world.execute(m))


def test_importing_the_module_again_replaces_its_entry(variant):
    module, _ = variant
    first = module.ENTRY
    importlib.reload(module)                        # a new entry, the same one again
    assert module.ENTRY is not first                 # (its spec function is a new object)
    assert envs.entry("planar_short_stick") is module.ENTRY
    assert envs.entry("planar_short_stick_pydmps2014") is module.ENTRY
    assert [e.name for e in envs.entries()].count("planar_short_stick") == 1


def test_the_gym_ids_of_a_world_added_before_hacob_mj_gym_are_registered_at_its_import(tmp_path):
    """A fresh process: the variant added first, Gymnasium imported after."""
    write_variant(tmp_path)
    code = ("import short_stick, gymnasium\nimport hacob_mj.gym\n"
            "assert 'test_registry/ShortStickSteps-v0' in gymnasium.registry\n"
            "print(sorted(hacob_mj.gym.ENVIRONMENTS))\n")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=tmp_path, timeout=120)
    assert done.returncode == 0, done.stderr
    assert "test_registry/ShortStick-v0" in done.stdout and "hacob_mj/PlanarTools-v0" in done.stdout


def entry(**fields):
    given = dict(name="my_world", description="mine", tags=("planar", "kinematic"),
                 world="hacob_mj.envs.kinematic:KinematicPlanarWorld", spec=planar_tools.planar_spec)
    given.update(fields)
    return envs.WorldEntry(**given)


@pytest.mark.parametrize("fields,error,match", [
    ({"tags": ("planar", "magnet")}, ValueError, r"world 'my_world': unknown tag 'magnet'; tags: planar, 3d"),
    ({"tags": ("planar", "planar")}, ValueError, "a tag given twice"),
    ({"name": "mine:world"}, ValueError, "a ':' makes an import path"),
    ({"name": ""}, ValueError, "a world's name must be"),
    ({"world": "not a path"}, ValueError, "world must be a callable or its import path"),
    ({"spec": None}, ValueError, "spec must be a callable"),
    ({"options": {"xml_path": "x.xml"}}, ValueError, "options may not set 'xml_path'"),
    ({"gym": (envs.GymEnv("mine/X-v0", "steps"),)}, ValueError,
     "Gymnasium id 'mine/X-v0' steps through a dm_control task, and the entry has none"),
    ({"gym": (envs.GymEnv("mine/X-v0", "episode"), envs.GymEnv("mine/X-v0", "episode"))}, ValueError,
     "given twice"),
    ({"gym": ("mine/X-v0",)}, ValueError, "gym takes GymEnv values"),
    ({"revision": 0}, ValueError, "world 'my_world': revision must be an integer >= 1; got 0"),
    ({"revision": 1.5}, ValueError, "revision must be an integer >= 1; got 1.5"),
])
def test_a_bad_entry_is_refused_naming_the_problem(fields, error, match):
    with pytest.raises(error, match=match):
        entry(**fields)


def test_an_entry_gives_its_revision_to_its_spec_in_every_dmp_set():
    assert entry().build_spec().revision == 1
    assert {entry(revision=3).build_spec(dmp=d).revision for d in DMP_SETS} == {3}
    assert all(e.revision == 1 for e in envs.BUILTIN)      # every shipped world as first recorded


def test_bad_gym_ids_are_refused():
    with pytest.raises(ValueError, match="expected 'namespace/Name-vN'"):
        envs.GymEnv("mine/X", "episode")
    with pytest.raises(ValueError, match="unknown kind 'episodes'; kinds: episode, steps"):
        envs.GymEnv("mine/X-v0", "episodes")
    assert set(hacob_mj.gym.ENTRY_POINTS) == set(envs.GYM_KINDS)


def test_a_taken_name_or_gym_id_or_a_missing_mjcf_is_refused_when_added(tmp_path, fresh_registry):
    with pytest.raises(ValueError, match=r"world 'planar_tools' is already registered \(the paper's 2D world"):
        envs.add(entry(name="planar_tools"))
    with pytest.raises(ValueError, match="world 'planar_tools_pydmps2014' is already registered"):
        envs.add(entry(name="planar_tools_pydmps2014"))       # the name of a world in another DMP set
    with pytest.raises(ValueError, match="Gymnasium id 'hacob_mj/PlanarTools-v0' is world 'planar_tools'"):
        envs.add(entry(gym=(envs.GymEnv("hacob_mj/PlanarTools-v0", "episode"),)))
    with pytest.raises(FileNotFoundError, match=r"world 'my_world': its MJCF .*nope\.xml does not exist"):
        envs.add(entry(mjcf=tmp_path / "nope.xml"))
    with pytest.raises(FileNotFoundError, match=r"world 'my_world': its MJCF: no model file 'nope\.xml'"):
        envs.add(entry(mjcf="nope.xml"))                       # a bare name: a file of models/
    assert "my_world" not in envs.names()
    mine = envs.add(entry(options={"clip_commands": False}))
    assert envs.names().count("my_world") == 1 and envs.entry("my_world_explauto2016") is mine
    assert envs.load("my_world").clip_commands is False
    with pytest.raises(TypeError, match="world 'my_world' fixes 'clip_commands'"):
        envs.load("my_world", clip_commands=True)
    with pytest.raises(ValueError, match="world 'my_world' is already registered"):
        envs.add(entry(world="hacob_mj.envs.planar_mujoco:MujocoPlanarWorld"))   # another world, same name
    with pytest.raises(TypeError, match="add takes a WorldEntry"):
        envs.add("my_world")


def test_register_keeps_working_beside_the_entries(fresh_registry):
    """The older form: one name, ``factory(**kwargs)`` and ``spec()``, no tags or task."""
    def factory():
        return envs.load("planar_tools_kinematic")

    def spec():
        return envs.spec("planar_tools_kinematic")

    envs.register("old_style", factory, spec, "registered the old way")
    envs.register("old_style", factory, spec, "registered the old way")       # again: replaced
    assert envs.describe()["old_style"] == "registered the old way" and envs.tags("old_style") == ()
    np.testing.assert_array_equal(envs.load("old_style").execute(np.zeros(12)),
                                  envs.load("planar_tools_kinematic").execute(np.zeros(12)))
    assert "old_style" not in envs.tagged("planar") and not envs.portable("old_style")
    with pytest.raises(KeyError, match="registered without an entry"):
        envs.entry("old_style")
    with pytest.raises(ValueError, match="'old_style' is already registered"):
        envs.register("old_style", lambda: None, spec)
    with pytest.raises(ValueError, match="'planar_tools' is already registered"):
        envs.register("planar_tools", factory, spec)


def test_the_shipped_entries():
    """One entry per world, each in every DMP set; the tags say what each world is; the
    dm_control tasks and Gymnasium ids are the entries'."""
    assert [e.name for e in envs.entries()[:6]] == ["planar_tools", "planar_tools_kinematic",
                                                    "planar_tools_kinematic_unclipped", "planar_tools_contact",
                                                    "arm3d_tools", "planar_tools_fast"]
    assert envs.BUILTIN == envs.entries()[:6]
    assert sorted(envs.dmp_world_name(e.name, dmp) for e in envs.BUILTIN for dmp in DMP_SETS) == sorted(envs._BUILTIN)
    assert envs.tagged("3d") == ["arm3d_tools", "arm3d_tools_explauto2016", "arm3d_tools_pydmps2014"]
    assert envs.tagged("contact") == sorted(envs.dmp_world_name("planar_tools_contact", d) for d in DMP_SETS)
    assert set(envs.tagged("kinematic")) | set(envs.tagged("mujoco")) == set(envs._BUILTIN)
    assert set(envs.tagged("magnets")).isdisjoint(envs.tagged("contact"))
    assert "planar_tools_fast" in envs.tagged("planar", "mujoco", "magnets")
    assert envs.entry("planar_tools_fast").dm_task is None and envs.entry("planar_tools_fast").gym == ()
    assert envs.entry("planar_tools_contact").dm_task.endswith("planar_contact:make_environment")
    assert envs.dm_env_names()[:3] == ["arm3d_tools", "planar_tools", "planar_tools_contact"]
    assert list(hacob_mj.gym.ENVIRONMENTS)[:6] == [g.id for e in envs.BUILTIN for g in e.gym]
    for e in envs.BUILTIN:
        assert e.mjcf is None or e.model_file().is_file()
    with pytest.raises(ValueError, match="unknown tag 'mujuco'; tags: planar"):
        envs.tagged("mujuco")
    with pytest.raises(ValueError, match="tagged takes one tag or more"):
        envs.tagged()


def test_listing_the_worlds_and_reading_specs_loads_no_simulator():
    code = textwrap.dedent("""
        import sys
        from hacob_mj import envs
        for name in envs.names():
            envs.spec(name)
        envs.describe(); envs.tagged("mujoco"); envs.dm_env_names(); envs.describe_dm_envs(); envs.entries()
        loaded = sorted(m for m in sys.modules if m.split(".")[0] in ("mujoco", "dm_control", "dm_env", "gymnasium"))
        assert loaded == [], loaded
        sims = {"planar_mujoco", "arm3d_mujoco", "planar_contact", "planar_fast", "physics_settings", "tool_task",
                "mujoco_world", "mujoco_rules"}
        assert sorted(m for m in sys.modules if m.rpartition(".")[2] in sims) == []
        envs.load("planar_tools")
        assert "mujoco" in sys.modules and "dm_control" not in sys.modules     # the task's, only for the task
        envs.dm_env("planar_tools")
        assert "dm_control" in sys.modules
    """)
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr


def test_stored_motor_sets_that_no_longer_grasp_are_refused_with_the_remedy():
    """The tests' stored grasping and ball-moving vectors are checked in the world itself:
    swapped (or stale after a physics change), they are refused, naming the command that
    remakes them."""
    import json

    from conftest import MOTOR_SETS, checked_motor_sets
    stored = json.loads(MOTOR_SETS.read_text())
    sets = checked_motor_sets("planar_tools", stored)
    assert set(sets) == {"random", "stick", "object"}
    swapped = {"planar_tools": {**stored["planar_tools"], "stick": stored["planar_tools"]["random"]}}
    with pytest.raises(AssertionError, match=r"no longer grasp a stick.*\['hand', 'object'\].*tests/conftest.py"):
        checked_motor_sets("planar_tools", swapped)
