"""A variant of the contact world that did not land, and what it measured: the steps that
may touch the ball at as few substeps as the tunnelling bound allows for that step, instead
of the MJCF's 68 (docs/contact.md#tried-not-landed-a-timestep-per-step).

The 68 substeps are set by the fastest stick the DMPs give (102 m/s: 0.060 m per substep,
under ball + stick radius). Most steps near the ball move the sticks far slower. This
variant (``PerStepTimestep``) takes, for each control or settling step that is not clear of
the ball (``ball_clearance``), a bound on how far a stick can move relative to the ball in
it (the held sticks' ``sum span_j rho_j``, a free stick's and the ball's speed x 0.04 s),
and runs n = ceil(bound / RES) substeps (between the coarse 3 and 68), the servos, welds
and damping retimed as the coarse settings are (``PhysicsSettings.retimed``) and the
contacts' time constant at 2 h of that step. ``RES`` is the largest move per substep:
0.065 (ball + stick radius) keeps only the tunnelling guarantee.

Against a reference at 272 substeps per step that may touch the ball (4 x finer), on the
grasping and ball-moving episodes of ``scripts/contact_coarse.py``, for the world as it is
(68) and the variant at each RES: same category, and the ball's final distance from the
reference's; then the cost on a contact learner's motor vectors (``--trial``, a trial of
``planar_tools_contact``; every 50th of its last 10 000 iterations), all worlds in turn.

    .venv/bin/hacob-mj trial --env planar_tools_contact --condition H-P-AMB --iterations 30000 --seed 2 --out runs/ct/trial-2.npz
    .venv/bin/python scripts/contact_timestep.py --trial runs/ct/trial-2.npz [--res 0.065 0.016 0.004]
"""
from __future__ import annotations

import argparse
import math
import sys
import time
from pathlib import Path

import mujoco
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from hacob_mj import envs, trial_log  # noqa: E402
from hacob_mj.analysis.behaviour import behaviour  # noqa: E402
from hacob_mj.bench.world import search_episodes  # noqa: E402
from hacob_mj.dmp import N_STEPS  # noqa: E402
from hacob_mj.envs import planar_spec as P  # noqa: E402
from hacob_mj.envs.planar_contact import CONTROL_STEP, MujocoContactWorld, dof_inertia, settle  # noqa: E402

BALL = P.LAYOUT.span("ball_x", "ball_y")


class PerStepTimestep(MujocoContactWorld):
    """The contact world whose steps that may touch the ball run n_t substeps (the module's
    docstring); ``n_min == n_max`` fixes n (272: the reference)."""

    def __init__(self, res: float, n_min: int = 3, n_max: int = 68):
        super().__init__()
        self.res, self.n_min, self.n_max = float(res), int(n_min), int(n_max)
        model = self.model
        self._inertia = dof_inertia(model, self.data)
        self._contact_geoms = np.flatnonzero((model.geom_contype == 2) | (model.geom_conaffinity == 2))
        self._fine_solref = model.geom_solref[self._contact_geoms].copy()
        self._settings = {}
        self.substeps_used = []

    def _settings_of(self, n: int):
        if n == self.substeps:
            return self.fine, self._fine_solref
        if n not in self._settings:
            s = self.fine.retimed(n, self._inertia)
            solref = self._fine_solref.copy()
            solref[:, 0] = 2 * s.timestep
            self._settings[n] = (s, solref)
        return self._settings[n]

    def _apply(self, n: int) -> None:
        s, solref = self._settings_of(n)
        s.apply(self.model, self.rules.welds)
        self.model.geom_solref[self._contact_geoms] = solref
        self.physics, self._rows = s, self._commands_by_step

    def _use(self, settings) -> None:
        super()._use(settings)
        self.model.geom_solref[self._contact_geoms] = self._fine_solref

    def _relative_move(self, prev, cmd) -> float:
        c, data, held = self.clearance, self.data, self.rules.held
        v = data.qvel[c.ball_dofs].tolist()
        span = [max(abs(math.pi * p - q), abs(math.pi * x - q))
                for p, x, q in zip(prev.tolist(), cmd.tolist(), data.qpos[c.qpos_adr].tolist())]
        worst = 0.0
        for i in range(len(c.rho)):
            if held[i]:
                move = math.fsum(s * r for s, r in zip(span, c._rho[i]))
            else:
                w, turns = data.qvel[c.stick_dofs[i]].tolist(), c.stick_turns[i]
                slide = math.hypot(*[x for x, t in zip(w, turns) if not t])
                move = (slide + sum(abs(x) for x, t in zip(w, turns) if t) * c.extent[i]) * CONTROL_STEP
            worst = max(worst, move)
        return worst + math.hypot(*v) * CONTROL_STEP

    def _substeps_for(self, t: int):
        traj, act = self._ctrl_traj, self._fine_ramp.actuators
        if t < N_STEPS:
            prev, cmd = (traj[t - 1, act] if t else self._fine_ramp.rest), traj[t, act]
        else:
            prev = cmd = traj[-1, act]
        n = min(self.n_max, max(self.n_min, math.ceil(self._relative_move(prev, cmd) / self.res)))
        return n, prev, cmd

    def _control_step(self, t: int) -> None:
        self._choose(t)
        if self.physics is not self.fine:
            return super()._control_step(t)
        n, prev, cmd = self._substeps_for(t)
        self.substeps_used.append(n)
        self._apply(n)
        model, data, act, full = self.model, self.data, self._fine_ramp.actuators, self._ctrl_traj[t]
        self._last_step = t
        self.step_substeps[t] = n
        for k in range(1, n + 1):
            data.ctrl[:] = full
            data.ctrl[act] = (1 - k / n) * prev + (k / n) * cmd
            mujoco.mj_step(model, data)
        self._use(self.fine)

    def _settle(self) -> None:
        def settings(k: int) -> int:
            if k:
                mujoco.mj_kinematics(self.model, self.data)
            if self.physics is not self.fine and self.physics is not self.coarse:
                self._use(self.fine)
            self._choose(N_STEPS + k)
            if self.physics is self.fine:
                n = self._substeps_for(N_STEPS + k)[0]
                self.substeps_used.append(n)
                self._apply(n)
            return self.physics.substeps
        self.settle_steps, self.settle_substeps, unsettled = settle(self.model, self.data, self._watch, settings)
        self.unsettled += unsettled


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--trial", required=True, help="a trial file of planar_tools_contact (its motor vectors)")
    ap.add_argument("--res", type=float, nargs="+", default=[0.065, 0.016, 0.004])
    args = ap.parse_args(argv)
    stick, obj = search_episodes(envs.load("planar_tools_kinematic"), 300, 100, seed=3, scan=40000)
    worlds = {"68 (as it is)": MujocoContactWorld(), "reference 272": PerStepTimestep(1e-9, 272, 272)}
    worlds.update({f"res {r:g}": PerStepTimestep(r) for r in args.res})
    rule = worlds["68 (as it is)"].spec.behaviour
    for name, M in (("grasping", stick), ("ball-moving", obj)):
        out = {k: w.execute_batch(M) for k, w in worlds.items()}
        ref = out["reference 272"]
        for k, S in out.items():
            if k == "reference 272":
                continue
            d = np.linalg.norm(S[:, BALL] - ref[:, BALL], axis=1)
            same = 100 * (behaviour(S, rule) == behaviour(ref, rule)).mean()
            print(f"{name} ({len(M)}), {k}: same category {same:.1f} %, ball from the reference's: median "
                  f"{np.median(d):.2g}, 90th percentile {np.percentile(d, 90):.2g}, max {d.max():.2g} m", flush=True)
    m = np.asarray(trial_log.load(args.trial).m)
    m = m[-10000::50]
    for k, w in worlds.items():
        if k == "reference 272":
            continue
        t = time.process_time()
        for x in m:
            w.execute(x)
        used = getattr(w, "substeps_used", [])
        extra = f"; substeps of the steps near the ball: mean {np.mean(used):.1f}" if used else ""
        print(f"cost, {k}: {1e3 * (time.process_time() - t) / len(m):.2f} ms per episode{extra}", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
