"""The compiled kernels: built ahead of time, loaded without numba, the same numbers as
their plain Python source, rebuilt when a source changes."""
import subprocess
import sys

import numpy as np
import pytest

from hacob_mj import compiled
from hacob_mj.agent import nn_index
from hacob_mj.envs import kinematic as K


def test_every_kernel_module_runs_compiled_here():
    # the test machine has a C compiler and numba: a failed build must fail here, not
    # fall back silently to the slow plain functions
    for module in compiled.MODULES:
        __import__(module)
        assert compiled.compiled_in_use(module), module
        assert compiled.kernels(module) is compiled.kernels(module)


def test_a_trial_process_never_loads_numba():
    # the point of building ahead of time: a process that runs the world and the learner
    # holds numpy's memory, not LLVM's
    code = ("import sys, numpy as np\n"
            "from hacob_mj.experiment.trial import run_trial\n"
            "run_trial('planar_tools_kinematic', 'H-P-AMB', 300, 0)\n"
            "from hacob_mj import compiled\n"
            "assert compiled.compiled_in_use('hacob_mj.agent.nn_index')\n"
            "print(sorted(m for m in sys.modules if m.split('.')[0] in ('numba', 'llvmlite')))\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"


def test_compiled_world_kernels_are_their_plain_python_source_bit_for_bit():
    # the plain functions (what runs where nothing can be compiled) give the same bytes
    rng = np.random.default_rng(4)
    traj = np.clip(np.concatenate([rng.uniform(-1, 1, (40, 50, 4)),
                                   np.repeat(rng.uniform(-1, 1, (40, 1, 4)), 50, axis=1)]), -1, 1)
    q = np.ascontiguousarray(traj[:, :, :3])
    fast = compiled.kernels(K.__name__)
    rad_c, rad_p = np.empty(traj.shape[:2] + (4,)), np.empty(traj.shape[:2] + (4,))
    fast._radians(q, rad_c)
    K._radians(q, rad_p)
    assert rad_c.tobytes() == rad_p.tobytes()
    cos, sin = np.cos(rad_c), np.sin(rad_c)
    grip = np.ascontiguousarray(traj[:, :, 3])
    outs = []
    for f in (fast._episodes, K._episodes):
        hand, mags, rows = np.empty((80, 50, 2)), np.empty((80, 50, 2, 2)), np.empty((80, 25))
        f(grip, cos, sin, K.GEOMETRY, K.SLOTS, hand, mags, rows)
        outs.append((hand, mags, rows))
    for a, b in zip(*outs):
        assert a.tobytes() == b.tobytes()


def test_compiled_knn_kernels_are_their_plain_python_source():
    rng = np.random.default_rng(5)
    p = np.vstack([rng.uniform(-1, 1, (300, 6)), rng.integers(0, 3, (100, 6)).astype(float)])
    index = nn_index.ExactIndex(6, use_tree=False, compiled=True)
    for x in p:
        index.add(x)
    approx = index._scan_ready()
    fast = compiled.kernels(nn_index.__name__)
    for x in (rng.uniform(-1, 1, 6), p[7], np.full(6, 0.5)):
        outs = []
        for f in (fast._scan_knn, nn_index._scan_knn):
            out = np.empty(20, dtype=np.int64)
            f(index._pt, index._sq, index._p, len(index), x, index._sq_max, 20, approx, out)
            outs.append(out)
        assert np.array_equal(*outs)


def test_the_extension_is_keyed_by_its_sources(monkeypatch, tmp_path):
    # an edited kernel source gets another extension: never a stale one
    key = compiled._key()
    source = tmp_path / "kinematic.py"
    source.write_text(open(K.__file__).read() + "\n# edited\n")
    real = compiled.importlib.util.find_spec

    def find_spec(name, *args):
        spec = real(name, *args)
        if name == K.__name__:
            spec.origin = str(source)
        return spec
    monkeypatch.setattr(compiled.importlib.util, "find_spec", find_spec)
    assert compiled._key() != key
    monkeypatch.setenv("HACOB_MJ_KERNELS_DIR", str(tmp_path / "cache"))
    assert compiled.extension_path().parent.parent == tmp_path / "cache"


def test_the_extension_is_built_for_this_processor_and_keyed_by_it(monkeypatch):
    # built for the processor it runs on, so another processor (a node sharing the cache
    # folder) must get another extension; unreadable, the generic instruction set
    here = compiled._processor()
    assert "flags" in here or "Features" in here            # Linux: /proc/cpuinfo's lines
    assert compiled.target_cpu() == "host"
    key = compiled._key()
    monkeypatch.setattr(compiled, "_processor", lambda: here + " avx9000")
    assert compiled._key() != key
    monkeypatch.setattr(compiled, "_processor", lambda: "")
    assert compiled.target_cpu() == ""


def test_a_failed_build_says_why_and_falls_back_to_the_plain_functions(monkeypatch, tmp_path):
    monkeypatch.setattr(compiled, "_LOADED", {})
    monkeypatch.setattr(compiled, "_EXT", None)
    monkeypatch.setattr(compiled, "_WARNED", False)
    monkeypatch.setattr(compiled, "_build", lambda target: (_ for _ in ()).throw(RuntimeError("no compiler")))
    monkeypatch.setenv("HACOB_MJ_KERNELS_DIR", str(tmp_path))
    with pytest.warns(RuntimeWarning, match="plain Python.*no compiler"):
        ns = compiled.kernels(K.__name__)
    assert ns._episodes is K._episodes
