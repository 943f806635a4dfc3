"""A MuJoCo tool-use world as a dm_control task, stepped one control step at a time.

The world's own MJCF, rule class and rule configuration (``mujoco_rules``), and the same
control step as its episode runner (``MujocoToolWorld._episode``), the one function
``ToolRules.control_step``: write the step's commands to the actuators, let the rules
release on a gripper change, run the substeps in one ``mj_step`` (``legacy_step=False``),
bring the positions up to date and let the rules grasp and catch. The task's
``before_step`` hands the step to the physics (``RampedPhysics.control``), whose
``step`` runs it around its substeps; ``after_step`` records the samples. A model that declares a joint-target ramp
(``hacob_ramp_substeps``, the 3-D world) runs the substeps one by one instead, each with
its ramped targets (``RampedPhysics``), as the episode runner does. Fed the clipped DMP
commands of motor parameters m step by step, the task's ``outcome`` at the last step
equals ``world.execute(m)`` (tests check it).

Every episode starts from rest and lasts 50 control steps; an action is one step's
commands in [-1, 1] (clipped): the joint targets in units of pi, then the gripper (open
when >= 0). The world has no extrinsic reward: ``get_reward`` is 0 and RL users put
their own on the observations (``hacob_mj.gym`` does, on goals in an outcome space).

Observations (world coordinates; angles in units of pi, velocities in units of pi / s):
``joint_angles`` and ``joint_velocities`` of the arm, ``hand`` (the gripper site), the
hand's orientation (planar: ``hand_angle``; 3-D: ``hand_axis``: ``hand_orientation``),
``gripper`` (the rules' state: +1 open, -1 closed, 0 before the first step), each stick's
magnet, ``ball``, ``box`` and ``box_distance`` (as in the outcome), and ``outcome``: the
world's outcome vector if the episode ended now (samples not yet reached hold the
current values), clipped to the spec's bounds. The episode runner's ``OutcomeReader``
(``outcome_reader``) writes it, on this simulation: the samples as they are reached, the
rest at each observation (``OutcomeReader.now``).
"""
from __future__ import annotations

import collections
from pathlib import Path

import mujoco
import numpy as np
from dm_control import mujoco as dm_mujoco
from dm_control.rl import control
from dm_env import specs

from ..dmp import N_STEPS
from .mujoco_rules import RuleConfig, ToolRules
from .mujoco_world import JointRamp, actuator_map, joint_ramp, substeps_of
from .outcome_reader import BoxOutcome, OutcomeReader
from .spec import WorldSpec


class RampedPhysics(dm_mujoco.Physics):
    """A ``Physics`` whose ``step(n)`` runs the control step the task has set
    (``control``: the rules and the step's actuator commands, used once) with
    ``ToolRules.control_step`` around its n substeps; without one, just the substeps.
    The substeps run one at a time, each with its row of ``substep_controls`` (n, nu) in
    ``data.ctrl``, when the task has set them for this step (a model with a joint-target
    ramp; they are used once); otherwise as the plain ``Physics.step``."""

    substep_controls: np.ndarray | None = None
    control: tuple | None = None

    def step(self, nstep: int = 1) -> None:
        pending = self.control
        if pending is None:
            self._substeps(nstep)
            return
        self.control = None
        rules, ctrl = pending
        rules.control_step(ctrl, lambda: self._substeps(nstep))

    def _substeps(self, nstep: int) -> None:
        rows = self.substep_controls
        if rows is None:
            super().step(nstep)
            return
        if len(rows) != nstep:
            raise ValueError(f"{nstep} substeps asked for, {len(rows)} rows of substep controls set")
        self.substep_controls = None
        model, data = self.model.ptr, self.data.ptr
        ctrl = data.ctrl
        with self.check_invalid_state():
            for row in rows:
                ctrl[:] = row
                mujoco.mj_step(model, data)


class ToolTask(control.Task):
    """Reset to rest, apply one step's commands, run the rules around each physics step.

    A world's task is this class given the world's parts (its ``make_environment``): its
    spec, whose ``OutcomeLayout`` lays out the outcome (docs/model.md#the-world: each
    per-step channel, hand position, gripper state, each magnet's position, at the sample
    steps, then the ball's final position, the box and the distance, ``box_outcome`` of
    the ball); its rule configuration and rule class; which command each actuator follows;
    and a ball that holds every position observed, ``reach`` around ``origin``: the hand
    is within the arm's length of the shoulder, and a stick and the ball move only when
    held (a stick at the hand, the ball on a magnet) and rest within that range too. The
    origin's length is the world's dimension, 2 (planar) or 3, which also says how the
    hand's orientation is observed (``hand_orientation``).

    A world whose episode runner does more (the contact world) says so: ``ramp_all``
    ramps every hinge's target across all the substeps of a control step (its episode
    runner's fine rows; otherwise the MJCF's ``hacob_ramp_substeps``, if any);
    ``settle(model, data, rules)`` runs after the last control step, before its
    observation (the contact world steps on until the ball is at rest); ``free_travel``
    is how much farther than ``reach`` the sticks and the ball may get (pushed)."""

    flat_observation: bool = False     # set by tool_environment, for observation_spec

    def __init__(self, spec: WorldSpec, rules: RuleConfig, rules_class: type[ToolRules],
                 commands: dict[str, int], box_outcome: BoxOutcome, origin: tuple[float, ...], reach: float,
                 ramp_all: bool = False, settle=None, free_travel: float = 0.0):
        if spec.layout is None:
            raise ValueError(f"world {spec.name!r}: a task needs its spec's outcome layout")
        if len(origin) not in (2, 3):
            raise ValueError(f"world {spec.name!r}: the task's origin must be 2-D or 3-D; got {origin}")
        self.spec = spec
        self._config, self._rules_class = rules, rules_class
        self._commands = dict(commands)
        self.n_commands = int(max(commands.values())) + 1
        self.sample_steps = tuple(spec.layout.sample_steps)
        self._box_outcome = box_outcome
        self.dims, self.origin, self.reach = len(origin), tuple(origin), float(reach)
        self.ramp_all, self._settle, self.free_travel = bool(ramp_all), settle, float(free_travel)
        self._rules: ToolRules | None = None

    # ------------------------------------------------------------------ binding
    def rules(self, physics) -> ToolRules:
        """The rule state bound to this physics' MjModel / MjData (built on first use)."""
        model, data = physics.model.ptr, physics.data.ptr
        if self._rules is None or self._rules.data is not data or self._rules.model is not model:
            self._rules = self._rules_class(model, data, self._config)
            self._bind(model)
        return self._rules

    def _bind(self, model) -> None:
        """Index arrays of this model: actuator -> command, and the arm's joints (those
        the non-gripper actuators drive, in command order)."""
        self._command_of_actuator = actuator_map(model, self._commands)
        gripper = self._command_of_actuator[self._rules.gripper_act]
        arm = sorted((int(k), int(model.actuator_trnid[a, 0]))
                     for a, k in enumerate(self._command_of_actuator) if k != gripper)
        joints = [j for _, j in arm]
        self.joint_names = tuple(mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_JOINT, j) for j in joints)
        self._qpos = np.array([model.jnt_qposadr[j] for j in joints])
        self._qvel = np.array([model.jnt_dofadr[j] for j in joints])
        # the joint-target ramp, as the world's episode runner applies it (mujoco_world.JointRamp)
        n = substeps_of(model)
        self._ramp = JointRamp(model, n, n) if self.ramp_all else joint_ramp(model)
        if self._ramp is not None:
            self._ramp_prev = self._ramp.rest.copy()
        # the episode's outcome so far: its samples are written as they are reached
        layout = self.spec.layout
        self._reader = OutcomeReader(self._rules, layout, self._box_outcome, self.spec.name)
        self._outcome = np.zeros(layout.dim)
        self._box_at, self._dist_at = [layout.index("box")], [layout.index("dist")]

    # ------------------------------------------------------------------ dm_control API
    def action_spec(self, physics):
        self.rules(physics)
        return specs.BoundedArray(shape=(self.n_commands,), dtype=np.float64, minimum=-1.0, maximum=1.0,
                                  name=",".join(self.joint_names + ("gripper",)))

    def initialize_episode(self, physics):
        """Rest state of everything (physics.reset_context has already reset MjData)."""
        self.rules(physics).reset()
        self._t = self._reached = 0
        if self._ramp is not None:
            if not isinstance(physics, RampedPhysics):
                raise TypeError("this model ramps its joint targets across the substeps (hacob_ramp_substeps): "
                                "its physics must be a tool_task.RampedPhysics (tool_environment builds one)")
            self._ramp_prev = self._ramp.rest.copy()

    def before_step(self, action, physics):
        action = np.asarray(action, dtype=float)
        if action.shape != (self.n_commands,):
            raise ValueError(f"action must have shape ({self.n_commands},) "
                             f"({', '.join(self.joint_names)}, gripper); got {action.shape}")
        if not np.all(np.isfinite(action)):
            raise ValueError(f"action must be finite; got {action}")
        rules = self.rules(physics)
        ctrl = np.clip(action, -1.0, 1.0)[self._command_of_actuator]
        if not isinstance(physics, RampedPhysics):
            raise TypeError("the task's control step runs in its physics' step: the physics must be a "
                            "tool_task.RampedPhysics (tool_environment builds one)")
        physics.control = (rules, ctrl)         # run by physics.step: ToolRules.control_step
        if self._ramp is not None:              # each substep's targets, as the world's
            act = self._ramp.actuators
            rows = np.repeat(ctrl[None], len(self._ramp.weights), axis=0)
            cur = ctrl[act]
            rows[:, act] = self._ramp.rows(self._ramp_prev, cur)
            physics.substep_controls = rows
            self._ramp_prev = cur

    def after_step(self, physics):
        # the step (rules included) ran in physics.step; here: its sample, if it has one
        k = self._reached
        if k < len(self.sample_steps) and self.sample_steps[k] == self._t:
            self._reader.sample(k, self._outcome)
            self._reached += 1
        if self._settle is not None and self._t == N_STEPS - 1:
            self._settle(physics.model.ptr, physics.data.ptr, self._rules)
        self._t += 1

    def get_observation(self, physics):
        rules = self.rules(physics)
        data = physics.data.ptr
        d = self.dims
        outcome = self._outcome
        self._reader.now(outcome, self._reached)
        obs = collections.OrderedDict()
        obs["joint_angles"] = data.qpos[self._qpos] / np.pi
        obs["joint_velocities"] = data.qvel[self._qvel] / np.pi
        obs["hand"] = rules.hand()[:d].copy()
        obs.update(self.hand_orientation(rules.hand_axis()))
        obs["gripper"] = np.array([rules.gripper_state])
        for i in range(len(rules.magnet_site)):
            obs[f"stick{i + 1}_magnet"] = rules.magnet(i)[:d].copy()
        obs["ball"] = rules.ball()[:d].copy()
        obs["box"] = outcome[self._box_at]                 # (1,): copies
        obs["box_distance"] = outcome[self._dist_at]
        obs["outcome"] = self.spec.clip(outcome)
        return obs

    def observation_spec(self, physics):
        """Bounded specs (the dm_env test mixin checks every observation against them).

        Angles lie within the commands' range [-1, 1] (the servos track to ~1e-5), with
        half a unit of margin; speeds within 2 / timestep units of pi / s, the fastest a
        servo that is deadbeat per physics step moves (the whole command range in one
        step); positions within ``reach`` of ``origin`` with a quarter of margin (welds
        lag by ~1e-4); the outcome within the spec's bounds."""
        rules = self.rules(physics)
        d, n_joints = self.dims, len(self.joint_names)
        speed = 2.0 / physics.model.opt.timestep
        where = (np.asarray(self.origin) - 1.25 * self.reach, np.asarray(self.origin) + 1.25 * self.reach)
        span = 1.25 * (self.reach + self.free_travel)
        pushed = (np.asarray(self.origin) - span, np.asarray(self.origin) + span)
        boxes = self.spec.spaces["boxes"]
        bounds = collections.OrderedDict()
        bounds["joint_angles"] = (np.full(n_joints, -1.5), np.full(n_joints, 1.5))
        bounds["joint_velocities"] = (np.full(n_joints, -speed), np.full(n_joints, speed))
        bounds["hand"] = where
        for name, size in self.hand_orientation(np.zeros(3)).items():
            bounds[name] = (-np.ones(size.shape), np.ones(size.shape))
        bounds["gripper"] = (-np.ones(1), np.ones(1))
        for i in range(len(rules.magnet_site)):
            bounds[f"stick{i + 1}_magnet"] = pushed
        bounds["ball"] = pushed
        bounds["box"] = (boxes.low[:1], boxes.high[:1])
        bounds["box_distance"] = (boxes.low[1:], boxes.high[1:])
        bounds["outcome"] = (self.spec.sensory_low, self.spec.sensory_high)
        if self.flat_observation:
            low = np.concatenate([lo for lo, _ in bounds.values()])
            high = np.concatenate([hi for _, hi in bounds.values()])
            bounds = collections.OrderedDict([(control.FLAT_OBSERVATION_KEY, (low, high))])
        return collections.OrderedDict(
            (name, specs.BoundedArray(shape=lo.shape, dtype=np.float64, minimum=lo, maximum=hi, name=name))
            for name, (lo, hi) in bounds.items())

    def get_reward(self, physics):
        return 0.0

    # ------------------------------------------------------------------ the outcome
    def hand_orientation(self, axis: np.ndarray) -> dict[str, np.ndarray]:
        """Observation entries for the hand's orientation, from the gripper site's x axis
        (the direction a held stick points): in the plane ``hand_angle``, the last
        segment's absolute angle in units of pi, wrapped to [-1, 1)
        (docs/model.md#the-world); in 3-D ``hand_axis``, the unit vector itself (a
        direction, not one angle)."""
        if self.dims == 3:
            return {"hand_axis": axis.copy()}
        angle = np.arctan2(axis[1], axis[0]) / np.pi
        return {"hand_angle": np.array([(angle + 1.0) % 2.0 - 1.0])}


def tool_environment(task: ToolTask, xml_path: str | Path, flat_observation: bool = False) -> control.Environment:
    """A ``dm_control.rl.control.Environment`` of ``task`` on the MJCF at ``xml_path``:
    50 control steps of ``hacob_substeps`` physics steps each, then the episode ends (and
    the next step resets it to rest)."""
    physics = RampedPhysics.from_xml_path(str(xml_path))
    task.flat_observation = flat_observation
    n_sub = substeps_of(physics.model.ptr)
    control_dt = physics.timestep() * n_sub
    # the environment ends an episode once step_count >= time_limit / control_dt; half a
    # step of margin keeps that exactly 50 whatever the rounding of the product
    time_limit = (N_STEPS - 0.5) * control_dt
    # legacy_step=False: one plain mj_step per control step, as the episode runner does
    # (per substep with a ramp: RampedPhysics)
    return control.Environment(physics, task, time_limit=time_limit, n_sub_steps=n_sub,
                               flat_observation=flat_observation, legacy_step=False)
