"""Discrete DMPs exactly as the 2016 code rolled them out (DESIGN.md section 3).

Four DMPs (3 joints + gripper), 2 basis functions each, start y0 = 0 at rest. The 2016
code used ``pydmps`` with dt = 2/50 for a run time of 1, so the 50 recorded steps cover
twice the nominal movement: that is what produced the published data, so we keep it.
"""
from __future__ import annotations

import numpy as np

N_DMPS = 4
N_BFS = 2
N_STEPS = 50
DT = 2.0 / N_STEPS
ALPHA_Y = 25.0
BETA_Y = ALPHA_Y / 4.0
ALPHA_X = 1.0
WEIGHT_SCALE = 500.0
N_PARAMS = N_DMPS * (N_BFS + 1)

CENTRES = -np.log(np.linspace(np.exp(-1.0), 1.05 - np.exp(-1.0), N_BFS))
WIDTHS = 2.0**1.5 / CENTRES


def _canonical() -> tuple[np.ndarray, np.ndarray]:
    """Phase x_t and normalised basis activations psi_t / sum(psi_t) of the 50 steps.

    They do not depend on the parameters, so they are computed once.
    """
    xs = np.empty(N_STEPS)
    x = 1.0
    for t in range(N_STEPS):
        x += -ALPHA_X * x * DT
        xs[t] = x
    psi = np.exp(-WIDTHS[None, :] * (xs[:, None] - CENTRES[None, :]) ** 2)
    return xs, psi / psi.sum(axis=1, keepdims=True)


PHASE, PSI_NORM = _canonical()


def check_motor(m: np.ndarray, n_params: int = N_PARAMS) -> np.ndarray:
    """Validate motor parameters: shape (n_params,) or (n, n_params), finite. Returns float64 2-D."""
    arr = np.asarray(m, dtype=float)
    squeeze_ok = arr.ndim == 1
    if arr.ndim == 1:
        arr = arr[None, :]
    if arr.ndim != 2 or arr.shape[1] != n_params:
        raise ValueError(
            f"motor parameters must have shape ({n_params},) or (n, {n_params}); got {np.shape(m)}"
        )
    if not np.all(np.isfinite(arr)):
        bad = np.argwhere(~np.isfinite(arr))
        raise ValueError(
            f"motor parameters must be finite; got {arr[tuple(bad[0])]} at index "
            f"{tuple(int(i) for i in bad[0]) if not squeeze_ok else int(bad[0][1])}"
        )
    return arr


def integrate(goal: np.ndarray, forcing: np.ndarray) -> np.ndarray:
    """Integrate the transformation system (DESIGN.md section 3) for the 50 steps, from
    y0 = 0 at rest, under any forcing term (scripts/dmp_variants.py drives it with others).

    ``goal`` (n, d), ``forcing`` (50, n, d): returns y (50, n, d).
    """
    y = np.zeros_like(goal)
    dy = np.zeros_like(goal)
    out = np.empty((N_STEPS, *goal.shape))
    for t in range(N_STEPS):
        ddy = ALPHA_Y * (BETA_Y * (goal - y) - dy) + forcing[t]
        dy += ddy * DT
        y += dy * DT
        out[t] = y
    return out


def _response_matrix() -> np.ndarray:
    """(50, 1 + N_BFS): y_t as a linear function of (goal, goal*w_0, ..., goal*w_{B-1}).

    The system is linear in the goal and in the forcing term, and the forcing term is
    goal * (psi_t . w) * x_t, so y_t = R_t . (goal, goal*w): one matrix product per
    batch instead of 50 Python-level steps. Built by integrating unit inputs.
    """
    forcing = np.zeros((N_STEPS, 1 + N_BFS, 1))
    for b in range(N_BFS):                                  # unit goal*w_b, zero goal
        forcing[:, 1 + b, 0] = PHASE * PSI_NORM[:, b]
    goal = np.array([[1.0]] + [[0.0]] * N_BFS)                # unit goal, no forcing
    return integrate(goal, forcing)[:, :, 0]


RESPONSE = _response_matrix()


def rollout(m: np.ndarray, n_dmps: int = N_DMPS) -> np.ndarray:
    """Trajectory of the DMPs driven by motor parameters ``m``, before clipping.

    ``m``: (3 n_dmps,) or (n, 3 n_dmps), clipped to [-1, 1]; ``m[:2 n_dmps]`` are the basis
    weights dimension-major (w[d, b] = 500 m[2d + b]), ``m[2 n_dmps:]`` the goals.
    Returns (50, n_dmps), or (n, 50, n_dmps) for a batch. Equal to the step-by-step
    integration up to rounding (tests check 1e-9).
    """
    single = np.ndim(m) == 1
    params = np.clip(check_motor(m, n_dmps * (N_BFS + 1)), -1.0, 1.0)
    out = _rollout(params, n_dmps)
    return out[0] if single else out


def _rollout(params: np.ndarray, n_dmps: int) -> np.ndarray:
    """``rollout`` of parameters already validated and in [-1, 1], shape (n, 3 n_dmps)."""
    n = params.shape[0]
    w = WEIGHT_SCALE * params[:, : n_dmps * N_BFS].reshape(n, n_dmps, N_BFS)
    goal = params[:, n_dmps * N_BFS :]
    inputs = np.concatenate([goal[:, :, None], goal[:, :, None] * w], axis=2)  # (n, d, 1+B)
    return np.einsum("tk,ndk->ntd", RESPONSE, inputs)


def commands(m: np.ndarray, n_dmps: int = N_DMPS, clip: bool = True) -> np.ndarray:
    """The per-step commands an episode executes: the rollout, each point clipped to
    [-1, 1] as DESIGN.md section 3 says (``clip=False`` keeps the raw rollout: the
    'unclipped' worlds, see docs/authors-data.md for why they exist)."""
    traj = rollout(m, n_dmps)
    return np.clip(traj, -1.0, 1.0) if clip else traj


def check_bounds(low, high, world: str) -> None:
    """A DMP world's motor bounds must lie within the DMPs' parameters' [-1, 1]: the world
    clips to its bounds (``World.execute``), which is then the DMPs' own clip too, and
    ``checked_commands`` need not clip again."""
    if not ((np.asarray(low) >= -1.0).all() and (np.asarray(high) <= 1.0).all()):
        raise ValueError(f"world {world!r}: DMP motor bounds must lie within [-1, 1]; "
                         f"got {np.min(low)} .. {np.max(high)}")


def checked_commands(params: np.ndarray, n_dmps: int = N_DMPS, clip: bool = True) -> np.ndarray:
    """``commands`` for a world that has already validated its motor parameters (shape
    (n, 3 n_dmps), finite) and clipped them to bounds ``check_bounds`` accepted: the same
    numbers without checking or clipping them twice."""
    traj = _rollout(params, n_dmps)
    return np.clip(traj, -1.0, 1.0) if clip else traj
