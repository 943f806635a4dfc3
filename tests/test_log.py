import json

import numpy as np
import pytest

from hacob_mj import trial_log as L


def make_log(n=5, k=2):
    rng = np.random.default_rng(0)
    return L.TrialLog(
        m=rng.uniform(-1, 1, (n, 12)), s=rng.uniform(-1, 1, (n, 25)),
        babbling_module=np.array([-1] * 2 + [1] * (n - 2)), interests=np.zeros((n, 6)),
        tool_iteration=np.arange(k), tool_goal=np.zeros((k, 2)), tool_choice=np.full(k, 3),
        meta={"env": "planar_tools_kinematic", "bootstrap": 2, "iterations": n - 2},
    )


def test_roundtrip_and_dtypes(tmp_path):
    path = make_log().save(tmp_path / "a" / "t.npz")
    back = L.load(path)
    assert back.m.dtype == np.float32 and back.babbling_module.dtype == np.int16
    assert back.meta["n"] == 5 and back.meta["complete"] is True
    with np.load(path, allow_pickle=False) as data:  # readable without pickle
        assert json.loads(str(data["meta"]))["env"] == "planar_tools_kinematic"
    assert not list(tmp_path.glob("a/.*tmp"))  # no temporary left behind


def test_same_log_same_bytes(tmp_path):
    a = make_log().save(tmp_path / "a.npz").read_bytes()
    b = make_log().save(tmp_path / "b.npz").read_bytes()
    assert a == b


def test_truncated_and_foreign_files_are_not_complete(tmp_path):
    path = make_log().save(tmp_path / "t.npz")
    data = path.read_bytes()
    (tmp_path / "cut.npz").write_bytes(data[: len(data) // 2])
    assert not L.is_complete(tmp_path / "cut.npz")
    with pytest.raises(ValueError, match="cut.npz"):
        L.load(tmp_path / "cut.npz")
    np.savez(tmp_path / "other.npz", x=np.zeros(3))
    with pytest.raises(ValueError, match="missing"):
        L.load(tmp_path / "other.npz")
    assert not L.is_complete(tmp_path / "absent.npz")
    assert L.is_complete(path)


def test_length_mismatch_is_refused(tmp_path):
    log = make_log()
    log.meta["iterations"] = 10
    path = log.save(tmp_path / "t.npz")
    with pytest.raises(ValueError, match="expected"):
        L.load(path)
    bad = make_log()
    bad.s = bad.s[:3]
    with pytest.raises(ValueError, match="rows"):
        bad.save(tmp_path / "u.npz")


def test_failed_write_keeps_the_old_file(tmp_path, monkeypatch):
    path = make_log().save(tmp_path / "t.npz")
    before = path.read_bytes()

    def boom(*a, **k):
        raise RuntimeError("disk full")

    monkeypatch.setattr(L.np, "savez_compressed", boom)
    with pytest.raises(RuntimeError):
        make_log(n=7).save(path)
    assert path.read_bytes() == before
    assert [p.name for p in tmp_path.iterdir()] == ["t.npz"]


def test_timing_sidecar(tmp_path):
    path = tmp_path / "trial-3.npz"
    L.save_timing(path, 12.5, worker=1)
    assert json.loads((tmp_path / "trial-3.timing.json").read_text()) == {"wall_time_s": 12.5, "worker": 1}


def test_written_files_are_readable_by_others(tmp_path):
    import os
    import stat
    path = make_log().save(tmp_path / "t.npz")
    mask = os.umask(0)
    os.umask(mask)
    assert stat.S_IMODE(path.stat().st_mode) == 0o666 & ~mask
