"""The planar tool-use world simulated in MuJoCo: ``envs.load("planar_tools")``.

An episode, from rest: the 12 motor parameters are rolled out as 4 DMPs (clipped to
[-1, 1]), giving 50 control steps of position targets (3 joints + gripper). Each control
step writes the commands to the actuators, lets ``ToolRules`` release on a gripper change,
runs the substeps of physics in one ``mj_step`` call, refreshes the positions, and lets
the rules grasp and catch. The 25 outcome values are read from the simulation: the
gripper site, the magnet sites and the ball body (DESIGN.md section 3 layout).

This is the fast path the learner calls once per iteration: raw ``mujoco`` bindings, one
model and data per world, index arrays computed once, no per-step allocation.

For rendering and inspection, ``world.model`` / ``world.data`` are the raw MuJoCo objects
and ``world.run_episode(m, on_step)`` runs one episode calling ``on_step(t, model, data)``
after each of the 50 control steps (rules applied, positions up to date).
"""
from __future__ import annotations

from pathlib import Path

import mujoco
import numpy as np

from ..dmp import N_STEPS, check_motor, rollout
from ..paths import model_path
from . import planar_spec as P
from .base import World
from .mujoco_rules import PLANAR_RULES, RuleConfig, ToolRules
from .mujoco_world import SUBSTEPS_NUMERIC, SimulationError, check_warnings, substeps_of  # noqa: F401 (re-exported)
from .mujoco_world import actuator_map as _actuator_map

MODEL_FILE = "planar_tools.xml"
# actuator name -> index of the command (3 joints + gripper) it receives
ACTUATOR_COMMANDS = {"joint1": 0, "joint2": 1, "joint3": 2, "gripper": 3, "gripper_right": 3}


def actuator_map(model: mujoco.MjModel, commands: dict[str, int] = ACTUATOR_COMMANDS) -> np.ndarray:
    """For each actuator of the model (in order), the index of its command (planar default)."""
    return _actuator_map(model, commands)


class MujocoPlanarWorld(World):
    """The paper's 2D world in MuJoCo. ``xml_path`` selects another MJCF (same names)."""

    def __init__(self, name: str = "planar_tools", xml_path: str | Path | None = None,
                 rules: RuleConfig = PLANAR_RULES):
        self.spec = P.planar_spec(name)
        self.xml_path = Path(xml_path) if xml_path is not None else model_path(MODEL_FILE)
        self.model = mujoco.MjModel.from_xml_path(str(self.xml_path))
        self.data = mujoco.MjData(self.model)
        self.rules = ToolRules(self.model, self.data, rules)
        self.substeps = substeps_of(self.model)
        self.command_of_actuator = actuator_map(self.model)
        m = self.model
        obj = mujoco.mjtObj
        self._hand = mujoco.mj_name2id(m, obj.mjOBJ_SITE, rules.gripper_site)
        self._magnets = list(self.rules.magnet_site)
        self._ball = self.rules.ball_body
        self._sample_steps = tuple(P.SAMPLE_STEPS)
        if self._sample_steps[-1] != N_STEPS - 1:
            raise ValueError("the last sample must be the last step (the ball is read there)")
        d = self.data
        self._hand_pos = d.site_xpos[self._hand]          # row views, see ToolRules
        self._mag_pos = [d.site_xpos[s] for s in self._magnets]
        self._ball_pos = d.xpos[self._ball]
        # the eq_data the MJCF declared; welds rewrite it at activation, reset restores it
        self._eq_data0 = m.eq_data.copy()

    # ------------------------------------------------------------------ episodes
    def commands(self, m: np.ndarray) -> np.ndarray:
        """The (50, 4) clipped commands of motor parameters m (validated, clipped)."""
        if np.ndim(m) != 1:
            raise ValueError(f"commands takes one motor vector of shape ({self.motor_dim},); got {np.shape(m)}")
        params = np.clip(check_motor(m, self.motor_dim), self.spec.motor_low, self.spec.motor_high)
        return np.clip(rollout(params[0]), -1.0, 1.0)

    def reset(self) -> None:
        """Everything at rest: qpos0, zero velocities, welds off, rule state cleared."""
        mujoco.mj_resetData(self.model, self.data)
        self.model.eq_data[:] = self._eq_data0
        self.rules.reset()
        mujoco.mj_forward(self.model, self.data)

    def _episode(self, ctrl_traj: np.ndarray, out: np.ndarray, episode: int) -> None:
        """Run one episode (ctrl_traj: (50, nu) actuator commands) and write the 25
        unclipped outcome values into ``out``. The hot loop of the project: per control
        step one ctrl copy, two rule calls, one mj_step of all substeps, one
        mj_kinematics so that the rules and the records see the positions after it."""
        model, data, rules = self.model, self.data, self.rules
        mujoco.mj_resetData(model, data)
        rules.reset()
        ctrl = data.ctrl
        hand, mag1, mag2, ball = self._hand_pos, self._mag_pos[0], self._mag_pos[1], self._ball_pos
        nsub = self.substeps
        step, kinematics = mujoco.mj_step, mujoco.mj_kinematics
        before, after = rules.before_physics, rules.after_physics
        t = 0
        for k, stop in enumerate(self._sample_steps):
            while t <= stop:
                ctrl[:] = ctrl_traj[t]
                before()
                step(model, data, nsub)
                kinematics(model, data)
                after()
                t += 1
            out[k] = hand[0]
            out[3 + k] = hand[1]
            out[6 + k] = rules.gripper_state
            out[9 + k] = mag1[0]
            out[12 + k] = mag1[1]
            out[15 + k] = mag2[0]
            out[18 + k] = mag2[1]
        out[21] = ball[0]
        out[22] = ball[1]
        check_warnings(data, episode)

    def _execute_batch(self, M: np.ndarray) -> np.ndarray:
        traj = np.clip(rollout(M), -1.0, 1.0)                    # (n, 50, 4)
        ctrl = np.ascontiguousarray(traj[:, :, self.command_of_actuator])   # (n, 50, nu)
        out = np.empty((M.shape[0], 25))
        for e in range(M.shape[0]):
            self._episode(ctrl[e], out[e], e)
        self.model.eq_data[:] = self._eq_data0
        box, dist = P.box_outcome(out[:, 21:23])
        out[:, 23] = box
        out[:, 24] = dist
        return out

    def run_episode(self, m, on_step=None) -> dict[str, np.ndarray]:
        """One episode from rest with per-step records, for rendering and inspection.

        ``on_step(t, model, data)``, if given, is called after each control step t (0-49),
        once the rules have been applied and the positions are up to date; it must not
        change the simulation. Returns per-step arrays: ``commands`` (50, 4), ``hand``
        (50, 2), ``hand_angle`` (50,) in units of pi, ``gripper`` (50,), ``magnets``
        (50, 2, 2) [step, stick, xy], ``ball`` (50, 2), ``held`` (50, 2) bool,
        ``caught_by`` (50,) (-1 while free), ``qpos`` (50, nq), and ``outcome`` (25,) -
        the same values ``execute(m)`` returns.
        """
        cmd = self.commands(m)
        ctrl_traj = cmd[:, self.command_of_actuator]
        model, data, rules = self.model, self.data, self.rules
        self.reset()
        rec = {
            "commands": cmd, "hand": np.empty((N_STEPS, 2)), "hand_angle": np.empty(N_STEPS),
            "gripper": np.empty(N_STEPS), "magnets": np.empty((N_STEPS, 2, 2)),
            "ball": np.empty((N_STEPS, 2)), "held": np.empty((N_STEPS, 2), dtype=bool),
            "caught_by": np.empty(N_STEPS, dtype=int), "qpos": np.empty((N_STEPS, model.nq)),
        }
        for t in range(N_STEPS):
            data.ctrl[:] = ctrl_traj[t]
            rules.before_physics()
            mujoco.mj_step(model, data, self.substeps)
            mujoco.mj_kinematics(model, data)
            rules.after_physics()
            rec["hand"][t] = data.site_xpos[self._hand][:2]
            xm = data.site_xmat[self._hand]
            rec["hand_angle"][t] = np.arctan2(xm[3], xm[0]) / np.pi
            rec["gripper"][t] = rules.gripper_state
            for i, s in enumerate(self._magnets):
                rec["magnets"][t, i] = data.site_xpos[s][:2]
            rec["ball"][t] = data.xpos[self._ball][:2]
            rec["held"][t] = rules.held
            rec["caught_by"][t] = rules.caught_by
            rec["qpos"][t] = data.qpos
            if on_step is not None:
                on_step(t, model, data)
        check_warnings(data, 0)
        from .kinematic import outcome  # the layout only: values come from the records above
        raw = outcome(rec["hand"][None], rec["gripper"][None], rec["magnets"][None], rec["ball"][-1][None])[0]
        rec["outcome"] = np.clip(raw, self.spec.sensory_low, self.spec.sensory_high)
        self.model.eq_data[:] = self._eq_data0
        return rec
