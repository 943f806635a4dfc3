"""The planar world with tool use through contact: ``envs.load("planar_tools_contact")``.
Its MJCF, rule configuration and registry entry are ``worlds.planar_tools_contact``'.

The arm, gripper, DMP commands, sticks and grasp are ``planar_tools``' (this class is a
``MujocoPlanarWorld`` on another MJCF, ``models/planar_tools_contact.xml``); the ball is
a damped body on the table that only a stick's geoms touch, with no magnet weld and no
magnet rule. Two things change in the episode loop, through ``MujocoToolWorld``'s hooks:

- the joint targets ramp linearly across the substeps of a control step (the gripper
  command does not), so that a held stick sweeps the way between two control steps
  instead of jumping it in the first substep, where no timestep could catch a contact
  (a deadbeat servo reaches any target in one substep); each control step still ends on
  its command, where the outcome is sampled;
- after the 50 control steps the world steps on, the commands held at their last value,
  until every stick and the ball are at rest (each dof's speed under ``REST_SPEED``) or
  ``SETTLE_LIMIT`` control steps have passed; then the ball's final position is read.

Until the first grasp of an episode nothing but the arm moves (sticks and ball asleep at
rest, no weld on, the arm's geoms touch nothing): no contact can happen, so those control
steps run at the coarse settings, those of ``planar_tools`` (``hacob_coarse_substeps`` = 3
substeps, the deadbeat gains of that timestep: ``PhysicsSettings.retimed``). The grasp
switches the physics to the MJCF's fine settings (68 substeps) before it places the
stick (docs/contact.md#coarse-until-the-first-grasp). From there on each control step,
and each settling step, runs fine if a stick may touch the ball during it and coarse
(without the ramp) if none can (``ball_clearance``; docs/contact.md#fine-only-near-the-ball).
Between episodes the model holds the MJCF's (fine) settings.

The load checks (``check_contact_model``, beside ``deadbeat.check_model``) refuse a model
that would tunnel, that lets anything but a stick touch the ball, that puts the ball
within the arm's reach, or whose damping cannot bring the ball to rest within the limit.
"""
from __future__ import annotations

import math
from pathlib import Path

import mujoco
import numpy as np

from ..dmp import DEFAULT_DMP, N_STEPS
from ..paths import model_path
from .ball_clearance import BallClearance
from .mujoco_world import JointRamp, substeps_of
from .physics_settings import CONTROL_STEP, PhysicsSettings, dof_inertia, mjcf_and_retimed
from .planar_mujoco import MujocoPlanarWorld, PlanarRules
from .rule_config import RuleConfig
from .spec import WorldSpec
from .worlds.planar_tools_contact import CONTACT_RULES, MODEL_FILE
# The fastest a point of a held stick moves (m/s): measured on the joint paths the ramp
# produces, over 100 000 random motor vectors (forestier2017, the fastest DMP set; as if
# stick 1, the longer, were held from step 2, the first a grasp allows): 102.0; on
# grasping and ball-moving episodes 75.0 and 48.3 (pydmps2014: 37.9, explauto2016: 39.7).
MAX_TIP_SPEED = 102.0
# A stick may move at most this fraction of (ball radius + stick radius) per physics
# step: its axis then never passes the ball's centre between two collision checks, and
# the contact pushes the ball along the stick's motion, not through it.
TUNNEL_FRACTION = 1.0
REST_SPEED = 1e-3                     # m/s (rad/s for a stick's hinge): at rest below it
SETTLE_LIMIT = 25                     # control steps (1 s) of stepping on at most
# the fastest the ball can leave a stick, as a multiple of the stick's speed: 2 (an
# elastic kick off an immovable stick) bounds it; the settling check uses it
BALL_SPEED_FACTOR = 2.0
COARSE_NUMERIC = "hacob_coarse_substeps"   # substeps per control step until the first grasp


def held_stick_speeds(M: np.ndarray, dmp: str = DEFAULT_DMP, first_step: int = 2, samples: int = 17) -> np.ndarray:
    """Per episode of motor parameters M (n, 12), the fastest a point of stick 1 (the
    longer) would move if it were held from control step ``first_step`` on (2: the first
    step after the earliest grasp), along the ramped joint paths (``samples`` points per
    control step). A point's speed along a rigid segment is convex, so the fastest is an
    end: the hand (the handle) or the far end; stick 2 lies within stick 1's span, so this
    bounds every point of either held stick. How MAX_TIP_SPEED was measured."""
    from ..dmp import checked_commands, dmp_set
    from . import planar_spec as P
    lengths, stick = np.array(P.SEGMENTS), float(P.STICKS[0][0])
    q = np.pi * checked_commands(np.asarray(M, dtype=float), dmp=dmp_set(dmp))[:, :, :3]
    q = np.concatenate([np.zeros((q.shape[0], 1, 3)), q], axis=1)         # from the rest angles
    rate = np.cumsum(np.diff(q, axis=1), axis=-1) / CONTROL_STEP           # absolute angular rates
    fastest = np.zeros(rate.shape[:2])
    for s in np.linspace(0.0, 1.0, samples):
        angle = 0.5 * np.pi + np.cumsum(q[:, :-1] + s * (q[:, 1:] - q[:, :-1]), axis=-1)
        arm = rate * lengths
        hx, hy = -(arm * np.sin(angle)).sum(-1), (arm * np.cos(angle)).sum(-1)        # the hand
        tx = hx - rate[..., 2] * stick * np.sin(angle[..., 2])                        # the far end
        ty = hy + rate[..., 2] * stick * np.cos(angle[..., 2])
        fastest = np.maximum(fastest, np.maximum(np.hypot(hx, hy), np.hypot(tx, ty)))
    return fastest[:, first_step:].max(axis=1)


def _name(model, kind, i: int) -> str:
    return mujoco.mj_id2name(model, kind, i) or f"#{i}"


def _body_geoms(model, body: int) -> list[int]:
    return [g for g in range(model.ngeom) if int(model.geom_bodyid[g]) == body]


def _collide(model, g1: int, g2: int) -> bool:
    return bool(model.geom_contype[g1] & model.geom_conaffinity[g2] or
                model.geom_contype[g2] & model.geom_conaffinity[g1])


def check_contact_model(model: mujoco.MjModel, data: mujoco.MjData, rules, where: str) -> dict:
    """Refuse (ValueError naming the number) a model whose ball could tunnel through a
    stick, be touched by anything else, be reached by the arm, or not come to rest within
    ``SETTLE_LIMIT``. ``data`` at rest. Returns the numbers checked."""
    D = mujoco.mjtDisableBit
    h = float(model.opt.timestep)
    if model.opt.disableflags & int(D.mjDSBL_CONTACT):
        raise ValueError(f"{where}: contacts are disabled (flag contact): nothing could move the ball")
    ball_geoms = _body_geoms(model, rules.ball_body)
    stick_geoms = {g for b in rules.stick_body for g in _body_geoms(model, b)}
    touching = [g for g in stick_geoms if any(_collide(model, g, b) for b in ball_geoms)]
    if not touching:
        raise ValueError(f"{where}: no stick geom collides with the ball (contype/conaffinity)")
    pairs = {(int(a), int(b)) for a, b in zip(model.pair_geom1, model.pair_geom2)}
    for g in range(model.ngeom):
        if g in stick_geoms or g in ball_geoms:
            continue
        if any(_collide(model, g, b) or (g, b) in pairs or (b, g) in pairs for b in ball_geoms):
            raise ValueError(f"{where}: geom {_name(model, mujoco.mjtObj.mjOBJ_GEOM, g)!r} collides with the "
                             "ball: only the sticks may move it (contype/conaffinity, contact pairs)")
    # tunnelling: the thinnest stick geom that touches the ball, the smallest ball geom
    r_ball = min(float(model.geom_size[g, 0]) for g in ball_geoms)
    r_stick = min(float(model.geom_size[g, 0]) for g in touching)
    step = MAX_TIP_SPEED * h
    allowed = TUNNEL_FRACTION * (r_ball + r_stick)
    if step > allowed:
        need = math.ceil(CONTROL_STEP * MAX_TIP_SPEED / allowed)
        raise ValueError(
            f"{where}: timestep {h:.6g} s lets a stick at the fastest speed the DMPs give a held stick "
            f"({MAX_TIP_SPEED:g} m/s) move {step:.4g} m per physics step, more than {TUNNEL_FRACTION:g} x "
            f"(ball radius {r_ball:g} + stick radius {r_stick:g}) = {allowed:.4g} m: it could pass through "
            f"the ball; the timestep must be at most {allowed / MAX_TIP_SPEED:.6g} s "
            f"(hacob_substeps >= {need}, the servo and weld gains with it)")
    # contacts that a timestep can resolve: MuJoCo's soft constraints need a time
    # constant of at least two steps
    for g in touching + ball_geoms:
        tc = float(model.geom_solref[g, 0])
        if 0 < tc < 2 * h * (1 - 1e-12):
            raise ValueError(f"{where}: geom {_name(model, mujoco.mjtObj.mjOBJ_GEOM, g)!r}: contact time constant "
                             f"{tc:.6g} s is below 2 x timestep = {2 * h:.6g} s: unstable")
    # the ball at rest is out of the arm's reach (the paper's premise): a bound on how far
    # any geom of the arm's tree gets from its first joint, the links stretched: the way
    # from joint to joint to the geom's centre, each slide joint's range, the geom's bound
    root = rules.gripper_body
    while int(model.body_parentid[root]) != 0:
        root = int(model.body_parentid[root])
    base = data.xanchor[int(model.body_jntadr[root])][:2]
    reach = 0.0
    for g in range(model.ngeom):
        b = int(model.geom_bodyid[g])
        if int(model.body_rootid[b]) != root:
            continue
        chain = []
        while b != 0:
            chain.append(b)
            b = int(model.body_parentid[b])
        joints = [j for c in reversed(chain)
                  for j in range(model.body_jntadr[c], model.body_jntadr[c] + model.body_jntnum[c])]
        points = [data.xanchor[j][:2] for j in joints] + [data.geom_xpos[g][:2]]
        length = sum(float(np.linalg.norm(points[i + 1] - points[i])) for i in range(len(points) - 1))
        slides = sum(float(np.abs(model.jnt_range[j]).max()) for j in joints
                     if model.jnt_type[j] == mujoco.mjtJoint.mjJNT_SLIDE)
        reach = max(reach, length + slides + float(model.geom_rbound[g]))
    ball_gap = float(np.linalg.norm(data.xpos[rules.ball_body][:2] - base)) - r_ball
    if reach >= ball_gap:
        raise ValueError(f"{where}: the arm reaches {reach:.4g} from its base and the ball's edge is {ball_gap:.4g} "
                         "from it: the ball must be out of the arm's reach")
    # settling: every stick and ball dof damped, explicitly stable, and at rest within
    # the limit from the fastest push (velocity decays as exp(-t / tau))
    if model.opt.disableflags & int(D.mjDSBL_DAMPER):
        raise ValueError(f"{where}: joint damping is disabled (flag damper): the ball would never come to rest")
    dofs = [int(d) for d in rules.ball_dofs] + [int(d) for s in rules.stick_dofs for d in s]
    inertias = dof_inertia(model, data)
    tau_max = 0.0
    for d in dofs:
        inertia = float(inertias[d])
        b = float(model.dof_damping[d])
        joint = _name(model, mujoco.mjtObj.mjOBJ_JOINT, int(model.dof_jntid[d]))
        if b <= 0:
            raise ValueError(f"{where}: joint {joint!r} has damping {b:g}: the ball (or a stick it hits) "
                             "would never come to rest")
        tau = inertia / b
        if h / tau > 0.1:
            raise ValueError(f"{where}: joint {joint!r}: damping {b:g} on inertia {inertia:.4g} decays in "
                             f"tau = {tau:.4g} s, under 10 timesteps ({10 * h:.4g} s): explicit damping "
                             "would be inaccurate or unstable")
        tau_max = max(tau_max, tau)
    v0 = BALL_SPEED_FACTOR * MAX_TIP_SPEED
    settle = tau_max * math.log(v0 / REST_SPEED)
    if settle > SETTLE_LIMIT * CONTROL_STEP:
        raise ValueError(f"{where}: the slowest damping (tau = {tau_max:.4g} s) takes {settle:.4g} s to bring "
                         f"{v0:g} m/s under {REST_SPEED:g} m/s, beyond the settling limit of {SETTLE_LIMIT} "
                         f"control steps ({SETTLE_LIMIT * CONTROL_STEP:g} s)")
    return {"timestep": h, "step_at_max_speed": step, "tunnel_allowed": allowed, "reach": reach,
            "ball_gap": ball_gap, "tau_max": tau_max, "settle_bound_s": settle}


def coarse_substeps_of(model: mujoco.MjModel, substeps: int) -> int:
    """The substeps per control step before the first grasp (custom numeric
    ``hacob_coarse_substeps``, 1 to the fine ``substeps``)."""
    i = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_NUMERIC, COARSE_NUMERIC)
    if i < 0:
        raise KeyError(f"the model has no custom numeric {COARSE_NUMERIC!r} (substeps per control step "
                       "before the first grasp)")
    n = int(model.numeric_data[model.numeric_adr[i]])
    if not 1 <= n <= substeps:
        raise ValueError(f"{COARSE_NUMERIC} must lie in [1, hacob_substeps = {substeps}], got {n}")
    return n


def _nothing() -> None:
    pass


def settle(model: mujoco.MjModel, data: mujoco.MjData, watch: np.ndarray, substeps) -> tuple[int, int, bool]:
    """After the 50 control steps: step on, the commands held, until every dof in ``watch``
    (the ball's and the sticks') moves slower than ``REST_SPEED`` or ``SETTLE_LIMIT``
    control steps have passed (with no grasp nothing has moved: no step); then the
    positions brought up to date. ``substeps``: the physics steps per control step, or a
    function of the settling step's index that gives them (and may change the model's
    settings first). Returns (control steps, physics steps, whether the limit was
    reached). The episode runner and the dm_control task both settle here."""
    steps = physics_steps = 0
    reached = False
    while np.abs(data.qvel[watch]).max() >= REST_SPEED:
        if steps == SETTLE_LIMIT:
            reached = True
            break
        n = substeps(steps) if callable(substeps) else substeps
        mujoco.mj_step(model, data, n)
        steps += 1
        physics_steps += n
    if steps:
        mujoco.mj_kinematics(model, data)
    return steps, physics_steps, reached


class ContactRules(PlanarRules):
    """``PlanarRules`` that call ``before_grasp()`` as a grasp begins (before the stick is
    placed and welded): there the contact world's physics goes fine."""

    def __init__(self, model, data, config):
        self.before_grasp = _nothing
        super().__init__(model, data, config)

    def place_stick(self, i: int) -> None:
        self.before_grasp()
        super().place_stick(i)


class MujocoContactWorld(MujocoPlanarWorld):
    """The planar world whose sticks push the ball. ``xml_path`` selects another MJCF
    (same names), ``spec`` another spec (``MujocoPlanarWorld``'s). ``coarse_until_grasp``
    False runs every step at the fine settings; ``coarse_clear_of_ball`` False runs every
    step from the first grasp on fine, as the world did before its steps clear of the ball
    went coarse (both for validation: docs/contact.md).

    Per episode, for inspection: ``grasp_step``, the control step at whose end the first
    grasp happened (-1: none), up to which the steps ran coarse; ``step_substeps`` (50,),
    the physics steps each control step ran (after the grasp: coarse where the step was
    clear of the ball, ``ball_clearance``); ``settle_steps``, the control steps the
    episode stepped on, ``settle_substeps`` their physics steps; ``unsettled``: the
    episodes that reached ``SETTLE_LIMIT`` still moving."""

    rules_class = ContactRules

    def __init__(self, name: str = "planar_tools_contact", xml_path: str | Path | None = None,
                 rules: RuleConfig = CONTACT_RULES, dmp: str = DEFAULT_DMP, spec: WorldSpec | None = None,
                 coarse_until_grasp: bool = True, coarse_clear_of_ball: bool = True):
        super().__init__(name, xml_path if xml_path is not None else model_path(MODEL_FILE), rules, dmp, spec)
        model = self.model
        if abs(self.substeps * model.opt.timestep - CONTROL_STEP) > 1e-12:
            raise ValueError(f"{self.xml_path}: {self.substeps} substeps of {model.opt.timestep:.6g} s "
                             f"must make one control step of {CONTROL_STEP} s (the DMP dt)")
        self.contact_checks = check_contact_model(model, self.data, self.rules, str(self.xml_path))
        # the fine settings (the MJCF's) and the coarse ones, checked deadbeat at their timestep
        coarse = coarse_substeps_of(model, self.substeps)
        self.fine, self.coarse = mjcf_and_retimed(model, self.data, self.rules.welds, self.substeps, coarse,
                                                  f"{self.xml_path} at {COARSE_NUMERIC} = {coarse}")
        self.coarse_until_grasp = bool(coarse_until_grasp)
        self.coarse_clear_of_ball = self.coarse_until_grasp and bool(coarse_clear_of_ball)
        self.physics = self.fine                  # the settings the model holds now
        # the joint-target ramps (mujoco_world.JointRamp: the arm's hinges; the fingers'
        # command stays a step, its sign is the gripper state): across the fine substeps,
        # across the coarse ones before the first grasp, and none in a clear step (the
        # step's command from the first substep on, as planar_tools)
        nc = self.coarse.substeps
        self._fine_ramp = JointRamp(model, self.substeps, self.substeps)
        self._coarse_ramp = JointRamp(model, nc, nc)
        self._clear_ramp = JointRamp(model, 1, nc)
        # the coarse rows: the rollout's inputs (commands, then the welds' on/off) per
        # physics step; the fine ones are the base's (_inputs, _commands_by_step)
        self._coarse_inputs = np.empty((1, N_STEPS * nc, self._inputs.shape[2]))
        self._coarse_rows = self._coarse_inputs[0, :, :model.nu]
        self._coarse_rows.shape = (N_STEPS, nc, model.nu)                    # (never a copy)
        self._rows = self._commands_by_step        # the rows of the settings in use
        self._ctrl_traj = None
        self._last_step = -1
        self.rules.before_grasp = self._to_fine
        self.clearance = BallClearance(model, self.data, self.rules, self._fine_ramp.actuators, REST_SPEED,
                                       CONTROL_STEP)
        self._grasped = False                 # this episode's first grasp has happened
        self._episode_number = 0              # the batch's, for the warnings' messages
        self._watch = np.concatenate([self.rules.ball_dofs, *self.rules.stick_dofs]).astype(int)
        self.grasp_step = -1
        self.step_substeps = np.zeros(N_STEPS, dtype=int)
        self.settle_steps = 0
        self.settle_substeps = 0
        self.unsettled = 0

    def _use(self, settings: PhysicsSettings) -> None:
        settings.apply(self.model, self.rules.welds)
        self.physics = settings
        self._rows = self._coarse_rows if settings is self.coarse else self._commands_by_step

    def _fill_controls(self, ctrl_traj: np.ndarray) -> None:
        """The coarse rows of every step (where the episode starts); the fine ones follow at
        the first grasp (``_to_fine``), or now for an all-fine world."""
        self._ctrl_traj = ctrl_traj
        if self.coarse_until_grasp:
            self._ramp_into(self._coarse_rows, ctrl_traj, self._coarse_ramp)
        else:
            self._ramp_into(self._commands_by_step, ctrl_traj, self._fine_ramp)

    def _episode(self, ctrl_traj, out, episode, on_step=None) -> None:
        """The base's episode from the coarse settings (the fine ones for an all-fine world);
        the model back at the fine ones after it."""
        self.grasp_step = -1
        self._grasped = False
        self._episode_number = episode
        self.step_substeps[:] = 0
        self._use(self.coarse if self.coarse_until_grasp else self.fine)
        try:
            super()._episode(ctrl_traj, out, episode, on_step)
        finally:
            self._use(self.fine)

    def _to_fine(self) -> None:
        """The switch, at a grasp (``ContactRules.before_grasp``): the fine settings, and the
        fine rows of the steps after the grasping one. Nothing but the arm has moved so far
        (a deadbeat servo reaches its target from any velocity), so the state carries over."""
        if self._grasped or not self.coarse_until_grasp:
            return
        self._grasped = True
        self.grasp_step = self._last_step
        self._ramp_into(self._commands_by_step, self._ctrl_traj, self._fine_ramp, self._last_step + 1)
        if self.coarse_clear_of_ball:       # a clear step: planar_tools' rows (no ramp)
            self._ramp_into(self._coarse_rows, self._ctrl_traj, self._clear_ramp, self._last_step + 1)
        self._use(self.fine)

    def _choose(self, t: int) -> None:
        """After the first grasp, the settings of control step ``t`` (``t`` = 50 and on:
        a settling step, the last commands held): coarse if it is clear of the ball."""
        if not (self._grasped and self.coarse_clear_of_ball):
            return
        traj, act = self._ctrl_traj, self._fine_ramp.actuators
        if t < N_STEPS:
            prev = traj[t - 1, act] if t else self._fine_ramp.rest
            cmd = traj[t, act]
        else:
            prev = cmd = traj[-1, act]
        settings = self.coarse if self.clearance.clear(prev, cmd) else self.fine
        if settings is not self.physics:
            self._use(settings)

    def _advance(self, controls: np.ndarray, t: int, u: int, episode: int, fresh: bool = False) -> None:
        """The base's, from the rows of the settings in use (after the first grasp: chosen
        at the stretch's first step). With nothing held the arm alone cannot touch the ball,
        so a stretch clear at its start stays clear while the ball and the sticks are at
        rest. Where one of them still moves (the ball coasting after a push, a stick it
        hit), the stretch runs one control step at a time, each chosen on its own: the
        clearance test bounds a coasting ball's way over one control step, not over a
        stretch of them (run as one, a stretch could go on coarse while the ball coasted
        into a stick)."""
        if u > t and self._grasped and self.coarse_clear_of_ball and np.any(self.data.qvel[self._watch]):
            for s in range(t, u + 1):
                if s > t:                     # the clearance reads positions (end_step's, at t)
                    mujoco.mj_kinematics(self.model, self.data)
                self._advance(controls, s, s, episode, fresh and s == t)
            return
        self._choose(t)
        if self.physics is self.coarse:
            controls = self._coarse_inputs[0]
        self._last_step = u
        self.step_substeps[t:u + 1] = self.physics.substeps
        super()._advance(controls, t, u, episode, fresh)

    def _control_step(self, t: int) -> None:
        """The substeps of control step t, each with its ramped command (after the first
        grasp at the settings ``_choose`` gives): the fine ones in one rollout (the bits of
        the same ``mj_step`` calls one by one), the coarse ones one by one."""
        self._choose(t)
        model, data = self.model, self.data
        ctrl = data.ctrl
        rows = self._rows[t]
        n = len(rows)
        self._last_step = t
        self.step_substeps[t] = n
        if self.physics is self.fine:
            self._run_rows(self._inputs[0, t * n:(t + 1) * n], self._episode_number)
            ctrl[:] = rows[-1]
            return
        for row in rows:
            ctrl[:] = row
            mujoco.mj_step(model, data)

    def _settle(self) -> None:
        """Step on, commands held, until every stick and ball dof is at rest or the limit
        (``settle``); each step at the settings ``_choose`` gives."""
        def settings(k: int) -> int:
            if k and self.coarse_clear_of_ball:
                mujoco.mj_kinematics(self.model, self.data)      # the clearance reads positions
            self._choose(N_STEPS + k)
            return self.physics.substeps
        self.settle_steps, self.settle_substeps, unsettled = settle(self.model, self.data, self._watch, settings)
        self.unsettled += unsettled


def make_environment(xml_path: str | Path | None = None, flat_observation: bool = False,
                     spec: WorldSpec | None = None):
    """The contact world as a ``dm_control.rl.control.Environment`` of 50 control steps:
    ``planar_tools``' task on this MJCF, every step at the fine settings with the joint
    targets ramped across its substeps, and after the last step the settling (``settle``)
    before its observation, so that the last step's ``outcome`` is that of
    ``MujocoContactWorld(coarse_until_grasp=False).execute(m)``, bit for bit, and the default
    world's within the agreement docs/contact.md gives. The sticks and the ball are observed
    anywhere a push can take them: the ball is out of reach once it is beyond the arm and a
    stick, and leaves a stick at most ``BALL_SPEED_FACTOR`` x ``MAX_TIP_SPEED``, so it coasts
    at most that x the slowest damping's time constant further (twice that for a stick it
    hits)."""
    from . import planar_spec as P
    from .tool_task import ToolTask, tool_environment      # dm_control: for the task only
    from .worlds.planar_tools import ACTUATOR_COMMANDS
    path = Path(xml_path) if xml_path is not None else model_path(MODEL_FILE)
    model = mujoco.MjModel.from_xml_path(str(path))
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    damped = model.dof_damping > 0
    tau = float((dof_inertia(model, data)[damped] / model.dof_damping[damped]).max())
    world = MujocoContactWorld
    reach = sum(P.SEGMENTS) + max(stick[0] for stick in P.STICKS)

    def settle_task(model, data, rules) -> None:
        watch = np.concatenate([rules.ball_dofs, *rules.stick_dofs]).astype(int)
        settle(model, data, watch, substeps_of(model))

    task = ToolTask(spec if spec is not None else P.planar_spec("planar_tools_contact"), CONTACT_RULES,
                    world.rules_class, ACTUATOR_COMMANDS, world.box_outcome, origin=(0.0, 0.0), reach=reach,
                    ramp_all=True, settle=settle_task,
                    free_travel=2.0 * BALL_SPEED_FACTOR * MAX_TIP_SPEED * tau)
    return tool_environment(task, path, flat_observation)
