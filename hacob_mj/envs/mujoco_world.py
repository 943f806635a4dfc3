"""What every MuJoCo tool-use world shares: model loading, the episode loop, stability checks.

An episode, from rest: the motor parameters are rolled out as DMPs (clipped to
[-1, 1]), giving 50 control steps of commands. Each control step is
``ToolRules.control_step`` (the one place its order is written, shared with the
dm_control task): it writes the commands to the actuators, lets the rules release on a
gripper change, runs the substeps of physics in one ``mj_step`` call, refreshes the
positions and lets the rules grasp and catch. The outcome, in the order of the spec's
``OutcomeLayout``, is written by the world's ``OutcomeReader`` (``outcome_reader``, the
dm_control task's too): the read-out points and the gripper state at the sample steps,
the ball at the end, then box and distance of a batch (the class's ``box_outcome``). The
stretches of control steps in which no rule can act run natively, in one
``mujoco.rollout`` call each (``_episode``), with the bits of the step-by-step loop.

``run_episode(m, on_step)`` runs the same loop with per-step records, for rendering and
inspection; its ``outcome`` is written by the same reader as ``execute``'s, so the two
cannot disagree.

A model may declare ``hacob_ramp_substeps`` = k (a custom numeric, 1 <= k <= substeps):
then each hinge actuator's target moves linearly from the previous control step's
command to this one over the first k substeps and holds it for the rest
(``ramp_weights``); the gripper's command stays a step (its sign is the gripper state).
Without it every substep gets the step's command, as in the planar worlds.
"""
from __future__ import annotations

import threading
from pathlib import Path

import mujoco
import mujoco.rollout
import numpy as np

from ..dmp import (DEFAULT_DMP, N_STEPS, check_bounds, check_motor, checked_commands, commands as dmp_commands,
                   dmp_set)
from .base import SimulationError, World
from .deadbeat import check_model
from .mujoco_rules import RuleConfig, ToolRules
from .outcome_reader import BoxOutcome, OutcomeReader
from .spec import WorldSpec

SUBSTEPS_NUMERIC = "hacob_substeps"
RAMP_NUMERIC = "hacob_ramp_substeps"
_FULLPHYSICS = mujoco.mjtState.mjSTATE_FULLPHYSICS.value
# what a rollout is given per step: the commands and the welds' on/off (a user input in
# MuJoCo's terms, not part of the physics state, which a rollout would otherwise reset)
_INPUTS = mujoco.mjtState.mjSTATE_CTRL.value | mujoco.mjtState.mjSTATE_EQ_ACTIVE.value


def substeps_of(model: mujoco.MjModel) -> int:
    """Physics steps per control step, from the MJCF's custom numeric ``hacob_substeps``."""
    i = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_NUMERIC, SUBSTEPS_NUMERIC)
    if i < 0:
        raise KeyError(f"the model has no custom numeric {SUBSTEPS_NUMERIC!r} (substeps per control step)")
    n = int(model.numeric_data[model.numeric_adr[i]])
    if n < 1:
        raise ValueError(f"{SUBSTEPS_NUMERIC} must be >= 1, got {n}")
    return n


def ramp_substeps_of(model: mujoco.MjModel) -> int | None:
    """The substeps over which the joint targets ramp (custom numeric
    ``hacob_ramp_substeps``), or None if the model declares no ramp."""
    i = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_NUMERIC, RAMP_NUMERIC)
    if i < 0:
        return None
    k, n = int(model.numeric_data[model.numeric_adr[i]]), substeps_of(model)
    if not 1 <= k <= n:
        raise ValueError(f"{RAMP_NUMERIC} must lie in [1, {SUBSTEPS_NUMERIC} = {n}], got {k}")
    return k


def ramp_weights(ramp: int, substeps: int) -> np.ndarray:
    """Per substep j, the weight w of this step's command in the target (1 - w) c[t-1] +
    w c[t]: (j + 1) / ramp over the first ``ramp`` substeps, exactly 1 from there on."""
    w = np.arange(1, substeps + 1, dtype=float) / ramp
    w[ramp - 1:] = 1.0
    return w


def hinge_actuators(model: mujoco.MjModel) -> np.ndarray:
    """The actuators that drive a hinge (the arm's; the fingers' slides are not ramped)."""
    return np.flatnonzero(model.jnt_type[model.actuator_trnid[:, 0]] == mujoco.mjtJoint.mjJNT_HINGE)


class JointRamp:
    """The joint-target ramp a model declares, as the episode runner and the dm_control task
    both apply it: the hinge actuators, the commands that hold them at their rest angles (a
    hinge servo's target is pi * command; the previous command of step 0) and each
    substep's weight (``ramp_weights``)."""

    def __init__(self, model: mujoco.MjModel, ramp: int, substeps: int):
        self.actuators = hinge_actuators(model)
        self.rest = model.qpos0[model.jnt_qposadr[model.actuator_trnid[self.actuators, 0]]] / np.pi
        self.weights = ramp_weights(ramp, substeps)[:, None]

    def rows(self, prev: np.ndarray, cur: np.ndarray) -> np.ndarray:
        """Each substep's targets (1 - w) prev + w cur of the ramped actuators: prev, cur
        (..., n) -> (..., substeps, n)."""
        w = self.weights
        return (1.0 - w) * prev[..., None, :] + w * cur[..., None, :]


def joint_ramp(model: mujoco.MjModel) -> JointRamp | None:
    """The model's ``JointRamp``, or None if it declares none."""
    ramp = ramp_substeps_of(model)
    return None if ramp is None else JointRamp(model, ramp, substeps_of(model))


def actuator_map(model: mujoco.MjModel, commands: dict[str, int]) -> np.ndarray:
    """For each actuator of the model (in order), the index of its command."""
    order = np.full(model.nu, -1)
    for name, k in commands.items():
        a = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_ACTUATOR, name)
        if a < 0:
            raise KeyError(f"the model has no actuator named {name!r}")
        order[a] = k
    if (order < 0).any():
        missing = [mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_ACTUATOR, a) for a in np.flatnonzero(order < 0)]
        raise KeyError(f"actuators without a command: {missing}")
    return order


def check_warnings(data: mujoco.MjData, episode: int) -> None:
    """Raise SimulationError if MuJoCo counted any warning during the episode.

    MuJoCo checks qpos, qvel and qacc for NaN, inf and huge values at every step and
    counts a warning (then, by default, resets the state): a count is how instability
    shows. Non-finite values left in the state are checked too.
    """
    counts = data.warning.number
    if np.count_nonzero(counts):
        w = int(np.flatnonzero(counts)[0])
        raise SimulationError(
            f"episode {episode}: MuJoCo warning {mujoco.mjtWarning(w).name} ({int(counts[w])} times, "
            f"last info {int(data.warning.lastinfo[w])}); the simulation is unstable, "
            f"refusing to return its outcome")
    if not (np.isfinite(data.qpos).all() and np.isfinite(data.qvel).all() and np.isfinite(data.qacc).all()):
        raise SimulationError(f"episode {episode}: non-finite qpos, qvel or qacc")


class MujocoToolWorld(World):
    """A tool-use world on one MJCF: DMP commands -> control steps -> outcome.

    ``commands`` maps actuator names to the index of the DMP dimension they follow; the
    spec's layout says what the outcome holds (its last sample step must be the last
    step). A subclass names its rules (``rules_class``) and, for a layout with box and
    distance, the function of the ball's final positions that gives them
    (``box_outcome``, a staticmethod: the spec's); its dm_control task takes both from
    the class, so that a world has one of each.
    """

    rules_class: type[ToolRules] = ToolRules
    box_outcome: BoxOutcome | None = None

    def __init__(self, spec: WorldSpec, xml_path: str | Path, rules: RuleConfig, commands: dict[str, int]):
        self.spec = spec
        self.xml_path = Path(xml_path)
        self.model = self._load_model(rules)
        self.data = mujoco.MjData(self.model)
        self.rules = self.rules_class(self.model, self.data, rules)
        self.substeps = substeps_of(self.model)
        self.reset()
        # the state at rest, where every episode starts (reset() has just put it there),
        # and whether the model has user data (not part of what a rollout sets)
        self._rest = np.empty(mujoco.mj_stateSize(self.model, _FULLPHYSICS))
        mujoco.mj_getState(self.model, self.data, self._rest, _FULLPHYSICS)
        self._keeps_userdata = self.model.nuserdata > 0
        check_model(self.model, self.data, self.rules, str(self.xml_path))
        self._running = threading.Lock()     # one episode at a time: the world is one simulation
        # quiet stretches run as mujoco.rollout calls on this very MjData (no thread pool),
        # from these buffers: the start state, and per physics step the commands and welds
        self._rollout = mujoco.rollout.Rollout(nthread=0)
        self._models, self._datas = [self.model], [self.data]
        nstate = mujoco.mj_stateSize(self.model, _FULLPHYSICS)
        self._state0 = np.empty((1, nstate))
        nphys = N_STEPS * self.substeps
        self._inputs = np.empty((1, nphys, mujoco.mj_stateSize(self.model, _INPUTS)))
        self._warnings = self.data.warning.number            # a live view of the counts
        # the inputs' command columns as (control step, substep, actuator): a view
        self._commands_by_step = self._inputs[0, :, :self.model.nu]
        self._commands_by_step.shape = (N_STEPS, self.substeps, self.model.nu)   # (never a copy)
        self.command_of_actuator = actuator_map(self.model, commands)
        # the joint-target ramp, if the MJCF declares one, and a buffer for the previous
        # steps' commands
        self.ramp_substeps = ramp_substeps_of(self.model)
        self._ramp = joint_ramp(self.model)
        self._ramp_prev = np.empty((N_STEPS, len(hinge_actuators(self.model))))   # the steps' previous commands
        self.n_dmps = int(max(commands.values())) + 1
        check_bounds(spec.motor_low, spec.motor_high, spec.name)
        self.dmp = dmp_set(spec.dmp or DEFAULT_DMP)
        if spec.motor_dim != 3 * self.n_dmps:
            raise ValueError(f"world {spec.name!r}: {self.n_dmps} commanded dimensions need "
                             f"{3 * self.n_dmps} motor parameters, the spec has {spec.motor_dim}")
        layout = spec.layout
        if layout is None:
            raise ValueError(f"world {spec.name!r}: a MuJoCo world needs its spec's outcome layout")
        self.sample_steps = layout.sample_steps
        self._sample_needs = [t in self.sample_steps for t in range(N_STEPS)]
        if self.sample_steps[-1] != N_STEPS - 1:
            raise ValueError(f"sample steps must end with the last step {N_STEPS - 1}; got {self.sample_steps}")
        self.outcome_reader = OutcomeReader(self.rules, layout, self.box_outcome, spec.name)

    def _load_model(self, rules: RuleConfig) -> mujoco.MjModel:
        """The world's MjModel from its MJCF (a world that changes the model as it loads it,
        ``planar_tools_fast``'s lighter arm, overrides this)."""
        return mujoco.MjModel.from_xml_path(str(self.xml_path))

    # ------------------------------------------------------------------ episodes
    def commands(self, m: np.ndarray) -> np.ndarray:
        """The (50, n_dmps) commands of motor parameters m (validated, clipped)."""
        if np.ndim(m) != 1:
            raise ValueError(f"commands takes one motor vector of shape ({self.motor_dim},); got {np.shape(m)}")
        params = np.clip(check_motor(m, self.motor_dim), self.spec.motor_low, self.spec.motor_high)
        return dmp_commands(params[0], self.n_dmps, dmp=self.dmp)

    def reset(self) -> None:
        """Everything at rest: qpos0, zero velocities, welds off, rule state cleared."""
        mujoco.mj_resetData(self.model, self.data)
        self.rules.reset()
        mujoco.mj_forward(self.model, self.data)

    def _episode(self, ctrl_traj: np.ndarray, out: np.ndarray, episode: int, on_step=None) -> None:
        """Run one episode (ctrl_traj: (50, nu) actuator commands) and write its unclipped
        outcome values (all but box and distance: ``OutcomeReader.finish``) into ``out``.

        A step *needs the rules* if it is sampled, closes the gripper (a grasp may happen)
        or has ``on_step``. The steps from one that needs them to the next run in one
        ``mujoco.rollout`` call (``_advance``): with nothing held, no rule can act before
        that step's physics (``before_physics`` would only note the gripper state, which
        ``idle`` does after it), so the same ``mj_step`` calls run on
        the same state, natively instead of one Python call per control step; the bits
        are those of the step-by-step loop. While a stick is held, every step is under
        the rules (a magnet may catch the ball after any of them)."""
        model, data, rules = self.model, self.data, self.rules
        control_step, physics = rules.control_step, self._control_step
        reader = self.outcome_reader
        samples = self.sample_steps
        # each step's gripper state by the rules' own test (open: command >= 0)
        is_open = ctrl_traj[:, rules.gripper_act] >= 0.0
        opened = is_open.tolist()
        if on_step is not None:
            needs = [True] * N_STEPS
        else:
            needs = self._sample_needs.copy()
            for t in (np.flatnonzero(is_open[:-1] > is_open[1:]) + 1).tolist():   # closing steps
                needs[t] = True
        # an episode that starts with a rollout needs no reset: a rollout sets every input
        # and the whole state it starts from (MuJoCo's integration state: the physics
        # state, controls, applied forces, mocap, welds, warm start), and the state at
        # rest is known. One that starts with a single step (a sample or on_step at step
        # 0) is reset first.
        fresh = not needs[0] and not self._keeps_userdata
        if not fresh:
            mujoco.mj_resetData(model, data)
        rules.reset()
        controls = self._inputs[0]                                   # one row per physics step
        self._fill_controls(ctrl_traj)
        k = 0
        t = 0
        while t < N_STEPS:
            if rules.n_held:                  # every step under the rules: ToolRules.control_step
                u = t
                control_step(ctrl_traj[t], lambda: physics(u))
                if not (rules.closing or rules.n_held or needs[t]):
                    t += 1
                    continue                  # just released, nothing to look at
            else:                             # quiet steps t..u-1, then step u, natively
                u = needs.index(True, t)
                self._advance(controls, t, u, episode, fresh)
                fresh = False
                # what before_physics would note for step u, with nothing held (no rule
                # acts before its physics), then the step's end as control_step's
                rules.idle((1.0 if opened[u - 1] else -1.0) if u else 0.0, 1.0 if opened[u] else -1.0)
                rules.end_step()
            if on_step is not None:
                on_step(u)
            if u == samples[k]:
                reader.sample(k, out)
                k += 1
            t = u + 1
        self._settle()
        reader.final(out)
        check_warnings(data, episode)

    def _advance(self, controls: np.ndarray, t: int, u: int, episode: int, fresh: bool = False) -> None:
        """Control steps t..u (inclusive) from the current state: one ``mj_step`` call for
        one step, else one ``mujoco.rollout`` call, given the welds as they are (which
        welds are on is an input to a rollout, not part of the state it starts from). A
        rollout clears MuJoCo's warning counts first, so they are checked before it; its
        own are checked before the next one or at the end of the episode. ``fresh``: the
        episode's first rollout, from the state at rest whatever the data holds.
        ``controls`` holds the episode's rows, the same number per control step (the
        substeps of the physics the step runs at: the contact world's coarse rows before a
        grasp, docs/contact.md)."""
        nsub = len(controls) // N_STEPS
        if u == t:
            self.data.ctrl[:] = controls[t * nsub, :self.model.nu]
            self._control_step(t)
            return
        self._run_rows(controls[t * nsub:(u + 1) * nsub], episode, fresh)

    def _run_rows(self, rows: np.ndarray, episode: int, fresh: bool = False) -> None:
        """Physics steps from the current state (``fresh``: from the state at rest), one
        per row of ``rows`` (a slice of an inputs buffer: the commands, then the welds'
        on/off, written here), in one ``mujoco.rollout`` call: the bits of as many
        ``mj_step`` calls."""
        model, data = self.model, self.data
        if fresh:                            # the episode's start: the state at rest
            self._state0[0] = self._rest
        else:
            if np.count_nonzero(self._warnings):     # the counts since the last rollout, which
                check_warnings(data, episode)        # a rollout clears; its own: at the next check
            mujoco.mj_getState(model, data, self._state0[0], _FULLPHYSICS)
        rows[:, model.nu:] = data.eq_active
        self._rollout.rollout_.rollout(self._models, self._datas, len(rows), _INPUTS, self._state0, None,
                                       rows[None], None, None, None)

    # ------------------------------------------------------------------ hooks
    # A world whose physics needs more than one command per control step or steps on after
    # the last control step (the contact world ramps its joint targets across the substeps
    # in its own way and steps on until its ball is at rest) overrides these; the
    # defaults are the magnet worlds' loop, with the MJCF's ramp if it declares one (the
    # 3-D world), without it unchanged (the planar world).
    def _fill_controls(self, ctrl_traj: np.ndarray) -> None:
        """Write each physics step's actuator commands into ``self._commands_by_step``
        (50, substeps, nu) from the control steps' ``ctrl_traj`` (50, nu): the step's
        command at every substep; with a ramp, each hinge's (1 - w) c[t-1] + w c[t] at
        substep weight w (``ramp_weights``; c[-1]: the rest angles)."""
        if self._ramp is None:
            self._commands_by_step[:] = ctrl_traj[:, None, :]
        else:
            self._ramp_into(self._commands_by_step, ctrl_traj, self._ramp)

    def _ramp_into(self, rows: np.ndarray, ctrl_traj: np.ndarray, ramp: JointRamp, first: int = 0) -> None:
        """rows[t] (substeps, nu) for control steps t >= ``first``: the step's command at
        every substep, and for ``ramp``'s actuators their ramped targets (c[-1]: the rest
        angles). The one ramp filling, for every row set a world keeps (the contact world's
        fine, coarse and clear rows, each with its ``JointRamp``)."""
        rows[first:] = ctrl_traj[first:, None, :]
        act = ramp.actuators
        cur = ctrl_traj[:, act]
        prev = self._ramp_prev
        prev[0] = ramp.rest
        prev[1:] = cur[:-1]
        rows[first:, :, act] = ramp.rows(prev[first:], cur[first:])

    def _control_step(self, t: int) -> None:
        """The physics of control step ``t`` from the current state, its command in
        ``data.ctrl`` (the substeps' rows are in ``self._commands_by_step[t]``); with a
        ramp, the substeps one by one, each with its row."""
        if self.ramp_substeps is None:
            mujoco.mj_step(self.model, self.data, self.substeps)
            return
        model, data = self.model, self.data
        ctrl = data.ctrl
        for row in self._commands_by_step[t]:
            ctrl[:] = row
            mujoco.mj_step(model, data)

    def _settle(self) -> None:
        """After the last control step, before the final values are read: nothing."""

    def _claim(self) -> None:
        """The world's simulation, for one caller at a time (RuntimeError otherwise); the
        caller releases ``self._running``."""
        if not self._running.acquire(blocking=False):
            raise RuntimeError(f"world {self.name!r} is already running an episode (another thread, or "
                               "on_step): a world is one simulation; give each thread its own world")

    def _execute_one(self, m: np.ndarray) -> np.ndarray:
        return self._outcomes(self.actuator_commands(m[None]))[0]

    def actuator_commands(self, M: np.ndarray) -> np.ndarray:
        """(n, 50, nu) actuator commands of validated, clipped motor parameters M (n, d)."""
        traj = checked_commands(M, self.n_dmps, dmp=self.dmp)             # (n, 50, n_dmps)
        return traj[:, :, self.command_of_actuator]                       # a new C-ordered array

    def _outcomes(self, ctrl: np.ndarray, on_step=None) -> np.ndarray:
        """The episodes of actuator commands ctrl (n, 50, nu), each from rest: their
        outcomes (n, sensory_dim), unclipped."""
        out = np.empty((ctrl.shape[0], self.sensory_dim))
        self._claim()
        try:
            for e in range(ctrl.shape[0]):
                self._episode(ctrl[e], out[e], e, on_step)
        finally:
            self._running.release()
        self.outcome_reader.finish(out)
        return out

    def _execute_batch(self, M: np.ndarray) -> np.ndarray:
        return self._outcomes(self.actuator_commands(M))          # M validated by execute_batch

    def run_episode(self, m, on_step=None) -> dict[str, np.ndarray]:
        """One episode from rest with per-step records, for rendering and inspection.

        ``on_step(t, model, data)``, if given, is called after each control step t (0-49),
        once the rules have been applied and the positions are up to date; it must not
        change the simulation. Returns per-step arrays: ``commands`` (50, n_dmps),
        ``hand`` (50, 3), ``hand_axis`` (50, 3) (the gripper site's x axis: where a held
        stick points), ``gripper`` (50,), ``magnets`` (50, n_sticks, 3), ``ball`` (50, 3),
        ``held`` (50, n_sticks) bool, ``caught_by`` (50,) (-1 while free), ``qpos``
        (50, nq), and ``outcome``: the values ``execute(m)`` returns.
        """
        if np.ndim(m) != 1:
            raise ValueError(f"run_episode takes one motor vector of shape ({self.motor_dim},); got {np.shape(m)}")
        return self.run_commands(self.commands(m), on_step)

    def _checked(self, cmd) -> np.ndarray:
        cmd = np.asarray(cmd, dtype=float)
        if cmd.shape != (N_STEPS, self.n_dmps) or not np.isfinite(cmd).all():
            raise ValueError(f"commands must be finite, of shape ({N_STEPS}, {self.n_dmps}); got {cmd.shape}")
        if np.abs(cmd).max() > 1.0:
            raise ValueError("commands must lie in [-1, 1] (units of pi for the joints)")
        return cmd

    def execute_commands(self, cmd) -> np.ndarray:
        """The outcome of given commands (50, n_dmps) in [-1, 1], by ``execute``'s own
        path (its native stretches), where ``run_commands`` steps one control step at a
        time: scripted movements through the learner's path."""
        out = self._outcomes(self._checked(cmd)[None, :, self.command_of_actuator])
        return self.spec.clip(out[0])

    def run_commands(self, cmd, on_step=None) -> dict[str, np.ndarray]:
        """``run_episode`` on given commands (50, n_dmps) in [-1, 1] instead of a DMP
        rollout: scripted movements (tests, demonstrations) under the same loop and rules."""
        cmd = self._checked(cmd)
        model, data, rules = self.model, self.data, self.rules
        n_sticks = len(rules.stick_body)
        rec = {
            "commands": cmd, "hand": np.empty((N_STEPS, 3)), "hand_axis": np.empty((N_STEPS, 3)),
            "gripper": np.empty(N_STEPS), "magnets": np.empty((N_STEPS, n_sticks, 3)),
            "ball": np.empty((N_STEPS, 3)), "held": np.empty((N_STEPS, n_sticks), dtype=bool),
            "caught_by": np.empty(N_STEPS, dtype=int), "qpos": np.empty((N_STEPS, model.nq)),
        }

        def record(t: int) -> None:
            rec["hand"][t] = rules.hand()
            rec["hand_axis"][t] = rules.hand_axis()
            rec["gripper"][t] = rules.gripper_state
            for i in range(n_sticks):
                rec["magnets"][t, i] = rules.magnet(i)
            rec["ball"][t] = rules.ball()
            rec["held"][t] = rules.held
            rec["caught_by"][t] = rules.caught_by
            rec["qpos"][t] = data.qpos
            if on_step is not None:
                on_step(t, model, data)

        out = self._outcomes(cmd[None, :, self.command_of_actuator], on_step=record)
        rec["outcome"] = self.spec.clip(out[0])
        return rec
