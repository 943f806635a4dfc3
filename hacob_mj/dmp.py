"""Discrete DMPs as the 2016 code rolled them out, in three named parameter sets
(docs/model.md#motor-commands).

Four DMPs (3 joints + gripper; five in 3D), 2 basis functions each, start y0 = 0 at rest,
alpha_y = 25, beta_y = alpha_y / 4, canonical alpha_x = 1, and dt = 2/50 for a run time of
1, so the 50 recorded steps cover twice the nominal movement: that is what produced the
published data. The sets differ in the basis functions and in whether the forcing term is
scaled by (goal - y0); all three map the desired phase values through -ln and compare the
result with the phase itself, as every pydmps version does:

- ``forestier2017`` (the default of every world): Forestier's pydmps fork as copied into
  explauto at 2d2ec8a, its branch for two basis functions: phase values 0.5 and 0.8,
  widths 8 B^2 / c^1.5, forcing not scaled. Closest to the authors' data on every
  DMP-dependent measure we can check (docs/authors-data.md).
- ``pydmps2014``: upstream pydmps of 2014-2016: phase values linspace(e^-1, 1.05 - e^-1),
  widths B^1.5 / c, forcing scaled by goal - y0. The DMP of the studies under
  results/pydmps2014/.
- ``explauto2016``: the fork as copied into explauto in June 2016 (640f1c5 / 75b80b7):
  phase values 0.4 and 0.8, widths B^1.5 / c, forcing not scaled.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .compiled import kernel, kernels

N_DMPS = 4
N_BFS = 2
N_STEPS = 50
DT = 2.0 / N_STEPS
ALPHA_Y = 25.0
BETA_Y = ALPHA_Y / 4.0
ALPHA_X = 1.0
WEIGHT_SCALE = 500.0
N_PARAMS = N_DMPS * (N_BFS + 1)


def _phase() -> np.ndarray:
    """The canonical system's phase x_t at the 50 recorded steps (x += -alpha_x x dt)."""
    xs = np.empty(N_STEPS)
    x = 1.0
    for t in range(N_STEPS):
        x += -ALPHA_X * x * DT
        xs[t] = x
    return xs


PHASE = _phase()


def integrate(goal: np.ndarray, forcing: np.ndarray) -> np.ndarray:
    """Integrate the transformation system for the 50 steps from y0 = 0 at rest, under any
    forcing term: ``ddy = alpha_y (beta_y (goal - y) - dy) + f; dy += ddy dt; y += dy dt``.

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


WIDTH_RULES = {
    "B^1.5/c": lambda c: N_BFS ** 1.5 / c,
    "8B^2/c^1.5": lambda c: 8.0 * N_BFS ** 2 / c ** 1.5,
}


@dataclass(frozen=True)
class DmpSet:
    """One parameter set: the basis functions' desired phase values, their width rule, and
    whether the forcing term is scaled by (goal - y0)."""

    name: str
    phases: tuple[float, ...]
    width_rule: str
    scaled: bool
    source: str
    centres: np.ndarray = field(init=False, repr=False, compare=False)
    widths: np.ndarray = field(init=False, repr=False, compare=False)
    psi_norm: np.ndarray = field(init=False, repr=False, compare=False)
    response: np.ndarray = field(init=False, repr=False, compare=False)

    def __post_init__(self):
        if len(self.phases) != N_BFS or not all(0.0 < p < 1.0 for p in self.phases):
            raise ValueError(f"DMP set {self.name!r}: {N_BFS} phase values in (0, 1) needed; got {self.phases}")
        if self.width_rule not in WIDTH_RULES:
            raise ValueError(f"DMP set {self.name!r}: unknown width rule {self.width_rule!r}; "
                             f"known: {', '.join(WIDTH_RULES)}")
        c = -np.log(np.asarray(self.phases, dtype=float))
        h = WIDTH_RULES[self.width_rule](c)
        psi = np.exp(-h[None, :] * (PHASE[:, None] - c[None, :]) ** 2)
        norm = psi / psi.sum(axis=1, keepdims=True)
        for k, v in (("centres", c), ("widths", h), ("psi_norm", norm)):
            object.__setattr__(self, k, v)
        object.__setattr__(self, "response", self._response_matrix())

    def _response_matrix(self) -> np.ndarray:
        """(50, 1 + N_BFS): y_t as a linear function of (goal, u_0, ..., u_{B-1}), where
        u_b = goal * w_b when the forcing is scaled and w_b when it is not.

        The system is linear in the goal and in the forcing term x_t (psi_t . w) [* goal],
        so y_t = R_t . (goal, u): one matrix product per batch instead of 50 Python-level
        steps. Built by integrating unit inputs."""
        forcing = np.zeros((N_STEPS, 1 + N_BFS, 1))
        for b in range(N_BFS):                               # unit u_b, zero goal
            forcing[:, 1 + b, 0] = PHASE * self.psi_norm[:, b]
        goal = np.array([[1.0]] + [[0.0]] * N_BFS)             # unit goal, no forcing
        return integrate(goal, forcing)[:, :, 0]


DMP_SETS = {s.name: s for s in (
    DmpSet("forestier2017", (0.5, 0.8), "8B^2/c^1.5", False,
           "Forestier's pydmps fork as copied into explauto (dmp_discrete.py at 2d2ec8a), two basis functions"),
    DmpSet("pydmps2014", (float(np.exp(-1.0)), float(1.05 - np.exp(-1.0))), "B^1.5/c", True,
           "upstream pydmps, 2014-2016"),
    DmpSet("explauto2016", (0.4, 0.8), "B^1.5/c", False,
           "the fork as copied into explauto in June 2016 (dmp_discrete.py at 640f1c5 / 75b80b7)"),
)}
DEFAULT_DMP = "forestier2017"


def dmp_set(name: str | DmpSet) -> DmpSet:
    """The parameter set called ``name`` (an error lists the known ones)."""
    if isinstance(name, DmpSet):
        return name
    try:
        return DMP_SETS[name]
    except (KeyError, TypeError):
        raise KeyError(f"unknown DMP set {name!r}; known: {', '.join(DMP_SETS)}") from None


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


def rollout(m: np.ndarray, n_dmps: int = N_DMPS, dmp: str | DmpSet = DEFAULT_DMP) -> np.ndarray:
    """Trajectory of the DMPs driven by motor parameters ``m``, before clipping.

    ``m``: (3 n_dmps,) or (n, 3 n_dmps), clipped to [-1, 1]; ``m[:2 n_dmps]`` are the basis
    weights dimension-major (w[d, b] = 500 m[2d + b]), ``m[2 n_dmps:]`` the goals.
    Returns (50, n_dmps), or (n, 50, n_dmps) for a batch. Equal to the step-by-step
    integration up to rounding (tests check 1e-9).
    """
    single = np.ndim(m) == 1
    params = np.clip(check_motor(m, n_dmps * (N_BFS + 1)), -1.0, 1.0)
    out = _rollout(params, n_dmps, dmp_set(dmp))
    return out[0] if single else out


def _rollout(params: np.ndarray, n_dmps: int, s: DmpSet, clip: bool = False) -> np.ndarray:
    """``rollout`` of parameters already validated and in [-1, 1], shape (n, 3 n_dmps);
    ``clip``: each point clipped to [-1, 1] (``commands``)."""
    out = np.empty((params.shape[0], N_STEPS, n_dmps))
    kernels(__name__).rollout_into(np.ascontiguousarray(params, dtype=float), n_dmps, s.response, s.scaled,
                                   clip, out)
    return out


assert N_BFS == 2, "rollout_into adds the three terms of y_t in einsum's order for 1 + 2 inputs"


@kernel("void(f8[:, :], i8, f8[:, :], b1, b1, f8[:, :, :])")
def rollout_into(params: np.ndarray, n_dmps: int, response: np.ndarray, scaled: bool, clip: bool,
                 out: np.ndarray) -> None:
    """out[i, t, d] = response[t] . (goal_d, u_d0, u_d1) for parameters (n, 3 n_dmps), where
    w_db = 500 m[2d + b], goal_d = m[2 n_dmps + d] and u = goal * w (scaled) or w: the
    numbers of ``np.einsum("tk,ndk->ntd", response, inputs)``, whose sum of three products
    is (first + third) + second, added to 0.0 (a sum of zeros is +0.0): tests/test_dmp.py
    checks the bits. ``clip``: then clipped to [-1, 1] as ``np.clip`` does."""
    for i in range(params.shape[0]):
        for d in range(n_dmps):
            goal = params[i, N_BFS * n_dmps + d]
            u0 = WEIGHT_SCALE * params[i, N_BFS * d]
            u1 = WEIGHT_SCALE * params[i, N_BFS * d + 1]
            if scaled:
                u0, u1 = goal * u0, goal * u1
            for t in range(response.shape[0]):
                y = 0.0 + ((response[t, 0] * goal + response[t, 2] * u1) + response[t, 1] * u0)
                if clip:
                    y = clip_value(y, -1.0, 1.0)
                out[i, t, d] = y


@kernel
def clip_value(x: float, low: float, high: float) -> float:
    """``np.clip``'s arithmetic for one finite value: max(x, low) then min(., high), each
    the first operand only when strictly beyond (the sign of a zero follows from it)."""
    x = x if x > low else low
    return x if x < high else high


def commands(m: np.ndarray, n_dmps: int = N_DMPS, clip: bool = True,
             dmp: str | DmpSet = DEFAULT_DMP) -> np.ndarray:
    """The per-step commands an episode executes: the rollout, each point clipped to
    [-1, 1] (``clip=False`` keeps the raw rollout: the 'unclipped' worlds, see
    docs/authors-data.md for why they exist)."""
    single = np.ndim(m) == 1
    params = np.clip(check_motor(m, n_dmps * (N_BFS + 1)), -1.0, 1.0)
    out = _rollout(params, n_dmps, dmp_set(dmp), clip)
    return out[0] if single else out


def check_bounds(low, high, world: str) -> None:
    """A DMP world's motor bounds must lie within the DMPs' parameters' [-1, 1]: the world
    clips to its bounds (``World.execute``), which is then the DMPs' own clip too, and
    ``checked_commands`` need not clip again."""
    if not ((np.asarray(low) >= -1.0).all() and (np.asarray(high) <= 1.0).all()):
        raise ValueError(f"world {world!r}: DMP motor bounds must lie within [-1, 1]; "
                         f"got {np.min(low)} .. {np.max(high)}")


def checked_commands(params: np.ndarray, n_dmps: int = N_DMPS, clip: bool = True,
                     dmp: str | DmpSet = DEFAULT_DMP) -> np.ndarray:
    """``commands`` for a world that has already validated its motor parameters (shape
    (n, 3 n_dmps), finite) and clipped them to bounds ``check_bounds`` accepted: the same
    numbers without checking or clipping them twice."""
    return _rollout(params, n_dmps, dmp_set(dmp), clip)
