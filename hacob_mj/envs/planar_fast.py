"""``planar_tools_fast``: the MuJoCo planar world at one substep per control step while
nothing is held (docs/model.md#the-fast-mujoco-world).

``planar_tools`` runs 3 substeps of 0.04 / 3 s in every control step. Three are needed
only while a stick is held: a weld corrects its error linearly, so a held stick turned by
a whole control step in one substep lags behind the hand's arc (sticks and ball then end
far off the kinematic model's: scripts/fast_world_substeps.py). With nothing held only the
arm moves, and a deadbeat servo of armature A reaches its target in one substep but for
the links' own inertia (eps A, eps ~ 1e-3 in planar_tools). So this world

- loads the same MJCF with the arm's links ``arm_mass_scale`` (0.01) times as heavy
  (every body but the sticks and the ball): eps ~ 1e-5, and one substep tracks the
  commands as closely as three (the numbers: docs/model.md#the-fast-mujoco-world);
- runs a control step's physics at ``idle_substeps`` (1) substeps, the servos' gains and
  the welds' stiffness retimed deadbeat (``PhysicsSettings.retimed``), whenever nothing is
  held when its physics runs (a release happens before the step's physics, a grasp
  after it), and at the MJCF's 3 substeps while a stick is held.

Nothing else changes: the rules, the outcome, the DMP. Its outcomes are not
``planar_tools``' bytes; docs/model.md#the-fast-mujoco-world gives their agreement with
the kinematic model. Between episodes the model holds the MJCF's settings.
"""
from __future__ import annotations

import math
from pathlib import Path

import mujoco
import numpy as np

from ..dmp import DEFAULT_DMP, N_STEPS
from .physics_settings import PhysicsSettings, mjcf_and_retimed
from .planar_mujoco import MujocoPlanarWorld
from .rule_config import RuleConfig
from .spec import WorldSpec
from .worlds.planar_tools import PLANAR_RULES


def lighter_arm(path: str | Path, rules: RuleConfig, scale: float) -> mujoco.MjModel:
    """The MJCF at ``path`` compiled with every geom outside the world body and the sticks'
    and the ball's bodies (the arm's links and fingers) ``scale`` times as heavy: its mass,
    or its density where the MJCF gives none (MjSpec's NaN)."""
    spec = mujoco.MjSpec.from_file(str(path))
    keep = {"world", rules.ball_body, *(s.body for s in rules.sticks)}
    for geom in spec.worldbody.find_all(mujoco.mjtObj.mjOBJ_GEOM):
        if geom.parent.name in keep:
            continue
        if math.isnan(geom.mass):
            geom.density *= scale
        else:
            geom.mass *= scale
    return spec.compile()


class MujocoPlanarFastWorld(MujocoPlanarWorld):
    """``MujocoPlanarWorld`` with a lighter arm, at ``idle_substeps`` per control step
    while nothing is held (the module's docstring). ``physics`` is the settings the model
    holds now (``held``: the MJCF's, or ``idle``)."""

    def __init__(self, name: str = "planar_tools_fast", xml_path: str | Path | None = None,
                 rules: RuleConfig = PLANAR_RULES, dmp: str = DEFAULT_DMP, spec: WorldSpec | None = None,
                 idle_substeps: int = 1, arm_mass_scale: float = 0.01):
        if isinstance(idle_substeps, bool) or not isinstance(idle_substeps, int) or idle_substeps < 1:
            raise ValueError(f"idle_substeps must be a positive integer; got {idle_substeps!r}")
        scale = float(arm_mass_scale)
        if not (math.isfinite(scale) and 0.0 < scale <= 1.0):
            raise ValueError(f"arm_mass_scale must lie in (0, 1]; got {arm_mass_scale!r}")
        self.arm_mass_scale = scale
        super().__init__(name, xml_path, rules, dmp, spec)
        if self._ramp is not None:
            raise ValueError(f"{self.xml_path}: the fast world runs the step's command at every substep; "
                             "its MJCF may not declare a joint ramp (hacob_ramp_substeps)")
        model = self.model
        self.held, self.idle = mjcf_and_retimed(model, self.data, self.rules.welds, self.substeps, idle_substeps,
                                                f"{self.xml_path} at {idle_substeps} substep(s) per control step")
        self.physics = self.held
        # the idle rows: a rollout's inputs (commands, then the welds' on/off) per physics
        # step at the idle settings; the held ones are the base's (_inputs)
        k = idle_substeps
        self._idle_inputs = np.empty((1, N_STEPS * k, self._inputs.shape[2]))
        self._idle_rows = self._idle_inputs[0, :, :model.nu]
        self._idle_rows.shape = (N_STEPS, k, model.nu)                       # (never a copy)

    def _load_model(self, rules: RuleConfig) -> mujoco.MjModel:
        return lighter_arm(self.xml_path, rules, self.arm_mass_scale)

    def _use(self, settings: PhysicsSettings) -> None:
        if settings is not self.physics:
            settings.apply(self.model, self.rules.welds)
            self.physics = settings

    def _fill_controls(self, ctrl_traj: np.ndarray) -> None:
        """The idle rows only: every physics step this world runs reads them (a quiet
        stretch's rollout, a single idle step's command) or ``data.ctrl`` (a held step, its
        command written by the rules), never the base's rows."""
        self._idle_rows[:] = ctrl_traj[:, None, :]

    def _episode(self, ctrl_traj, out, episode, on_step=None) -> None:
        """The base's episode (the planar world's, with its rerun), the model back at the
        MJCF's settings after it."""
        try:
            super()._episode(ctrl_traj, out, episode, on_step)
        finally:
            self._use(self.held)

    def _advance(self, controls: np.ndarray, t: int, u: int, episode: int, fresh: bool = False) -> None:
        """The base's stretch of quiet steps (nothing held), from the idle rows."""
        self._use(self.idle)
        super()._advance(self._idle_inputs[0], t, u, episode, fresh)

    def _control_step(self, t: int) -> None:
        """Control step ``t``'s physics at the settings of what is held as it runs."""
        self._use(self.held if self.rules.n_held else self.idle)
        mujoco.mj_step(self.model, self.data, self.physics.substeps)
