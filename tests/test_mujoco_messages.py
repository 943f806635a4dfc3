"""MuJoCo's warning messages during a trial are counted, not printed (envs.mujoco_messages)."""
import ctypes
import threading

import mujoco
import numpy as np

from hacob_mj.envs.mujoco_messages import counted_warnings
from hacob_mj.envs.planar_mujoco import MujocoPlanarWorld
from test_mujoco_world import REGRASP_WITH_BALL

XML = "<mujoco><worldbody><body><joint type='slide'/><geom size='.1' mass='1'/></body></worldbody></mujoco>"


def unstable_step():
    model = mujoco.MjModel.from_xml_string(XML)
    data = mujoco.MjData(model)
    data.qvel[0] = np.nan
    mujoco.mj_step(model, data)


def test_messages_are_counted_for_the_counting_thread_and_the_handler_put_back(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    original = mujoco.get_mju_user_warning()
    got = []
    for previous in (None, got.append, ctypes.CFUNCTYPE(None, ctypes.c_char_p)(got.append)):
        mujoco.set_mju_user_warning(previous)
        try:
            with counted_warnings() as outer:
                unstable_step()
                with counted_warnings() as inner:
                    unstable_step()
                    unstable_step()
                # another thread that does not count: to the handler there before, not counted here
                other = threading.Thread(target=unstable_step)
                other.start()
                other.join()
            assert (outer.count, inner.count) == (1, 2)
            assert inner.first[0].startswith("Nan, Inf or huge value in QVEL at DOF 0")
            unstable_step()                          # the handler there before, back in place
        finally:
            mujoco.set_mju_user_warning(original)
        if previous is None:
            assert capsys.readouterr().err.count("WARNING: Nan, Inf or huge value in QVEL") == 1
            assert (tmp_path / "MUJOCO_LOG.TXT").read_text().count("QVEL") == 1     # MuJoCo's own, after
        else:
            assert len(got) == 2 and all(b"QVEL at DOF 0" in bytes(m, "utf-8") if isinstance(m, str) else
                                         b"QVEL at DOF 0" in m for m in got)
            got.clear()


def test_a_trials_rerun_episodes_are_counted_not_printed(tmp_path, monkeypatch, capfd):
    """The regrasp that MuJoCo finds unstable (and the world runs again) leaves no message
    in the output and no MUJOCO_LOG.TXT; the count says how many there were."""
    monkeypatch.chdir(tmp_path)
    world = MujocoPlanarWorld()
    with counted_warnings() as count:
        s = world.execute(np.array(REGRASP_WITH_BALL))
    assert np.isfinite(s).all() and world.rules.regrasped_caught
    assert count.count >= 1 and "QACC at DOF 13" in count.first[0]
    captured = capfd.readouterr()
    assert "WARNING" not in captured.out + captured.err
    assert not (tmp_path / "MUJOCO_LOG.TXT").exists()


class WarningWorld:
    """The kinematic world, with one unstable MuJoCo step beside every third episode."""

    def __init__(self):
        from hacob_mj import envs
        self.kinematic = envs.load("planar_tools_kinematic")
        self.spec, self.calls = self.kinematic.spec, 0

    def execute(self, m):
        self.calls += 1
        if self.calls % 3 == 0:
            unstable_step()
        return self.kinematic.execute(m)


def warning_trial(task, on_progress):
    from hacob_mj.experiment.trial import run_trial
    return run_trial(WarningWorld(), task.condition, task.iterations, task.seed)


def test_a_trial_reports_its_count_in_its_sidecar_and_its_result(tmp_path, monkeypatch, capfd):
    import json
    from hacob_mj.experiment.plan import TrialTask
    from hacob_mj.experiment.trial import run_trial
    from hacob_mj.experiment.worker import execute
    from hacob_mj.trial_log import timing_path
    monkeypatch.chdir(tmp_path)
    trial = run_trial(WarningWorld(), "F-RmB", 50, 0)           # 100 bootstrap + 50 episodes
    assert trial.mujoco_warnings == 50
    sidecar = json.loads(timing_path(trial.save(tmp_path / "t.npz")).read_text())
    assert sidecar["mujoco_warnings"] == 50
    task = TrialTask("F-RmB", "F-RmB", {}, "planar_tools_kinematic", 0, 50, 150)
    result = execute(task, tmp_path, f"{__name__}:warning_trial")
    assert result["status"] == "done" and result["mujoco_warnings"] == 50
    assert json.loads(timing_path(tmp_path / task.relpath).read_text())["mujoco_warnings"] == 50
    captured = capfd.readouterr()
    assert "WARNING" not in captured.out + captured.err
