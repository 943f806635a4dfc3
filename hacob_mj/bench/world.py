"""``hacob-mj bench world``: episodes per second of the worlds, on one core.

Figures: the MuJoCo world one episode per ``execute`` call (the learner's path: one call
per iteration), on random motor parameters and on episodes that move the ball (welds
active most of the episode: the costly case); the same two for ``planar_tools_fast`` (one
substep while nothing is held); the MuJoCo world batched; the kinematic world
batched; and the raw physics floor: the same number of physics steps per episode with no
Python work in between (one ``mj_step`` call of 50 x substeps after ``mj_resetData``), and
with the Python loop of 50 bare ``mj_step(substeps)`` calls; and the physics of the same
random episodes alone: their commands, every physics step, in one ``mujoco.rollout`` call
(no rule acts, the welds stay off: what ``execute`` would cost with nothing but the
simulation, the arm moving as it does). Each figure is the best of
``--world-repeats`` timings (wall clock, ``time.perf_counter``); the CPU time of the same
run is printed too, since the machine may be shared.
"""
from __future__ import annotations

import time

import numpy as np


def add_arguments(parser) -> None:
    g = parser.add_argument_group("world section")
    g.add_argument("--world-episodes", type=int, default=1000,
                   help="episodes per timing of the MuJoCo world (default 1000)")
    g.add_argument("--world-kinematic-episodes", type=int, default=20000,
                   help="episodes per timing of the kinematic world (default 20000)")
    g.add_argument("--world-repeats", type=int, default=3, help="timings per figure, best kept (default 3)")


def search_episodes(kinematic, n_stick: int, n_object: int, seed: int = 2016,
                    scan: int = 40000) -> tuple[np.ndarray, np.ndarray]:
    """Motor parameters whose kinematic episode grasps a stick (category 'stick') and ones
    that move the ball ('object'): random scanning finds the former (~0.8 %), rounds of
    Gaussian perturbations (sigma 0.1) of them and then of the ball-moving ones found give
    the latter. Deterministic in ``seed``."""
    from ..analysis.behaviour import OBJECT, STICK, behaviour
    rule = kinematic.spec.behaviour
    rng = np.random.default_rng(seed)
    M = rng.uniform(-1, 1, (scan, kinematic.motor_dim))
    cat = behaviour(kinematic.execute_batch(M), rule)
    stick, found = M[cat == STICK], [M[cat == OBJECT]]
    seeds = stick
    for copies in (30, 10, 5):
        if len(seeds) == 0:
            break
        P = np.clip(np.repeat(seeds, copies, axis=0) + rng.normal(0, 0.1, (len(seeds) * copies, M.shape[1])), -1, 1)
        seeds = P[behaviour(kinematic.execute_batch(P), rule) == OBJECT]
        found.append(seeds)
    obj = np.concatenate(found)
    return stick[:n_stick], obj[rng.permutation(len(obj))[:n_object]]


def boxed_episodes(kinematic, obj: np.ndarray, seed: int = 3, copies: int = 60,
                   sigma: float = 0.05) -> np.ndarray:
    """Motor parameters whose kinematic episode ends with the ball in a box: Gaussian
    perturbations (``sigma``, ``copies`` of each) of the ball-moving ``obj``. Deterministic
    in ``seed``."""
    rng = np.random.default_rng(seed)
    M = np.clip(np.repeat(obj, copies, axis=0) + rng.normal(0, sigma, (len(obj) * copies, obj.shape[1])), -1, 1)
    return M[kinematic.execute_batch(M)[:, kinematic.spec.box_index] > 0]


def _best(fn, repeats: int) -> tuple[float, float]:
    """(best wall seconds, CPU seconds of that run) of ``fn()`` over ``repeats`` runs."""
    best = (float("inf"), float("inf"))
    for _ in range(repeats):
        w0, c0 = time.perf_counter(), time.process_time()
        fn()
        wall, cpu = time.perf_counter() - w0, time.process_time() - c0
        if wall < best[0]:
            best = (wall, cpu)
    return best


def physics_floor(world, episodes: int, repeats: int) -> dict:
    """The MuJoCo world's physics alone: per episode mj_resetData and 50 x substeps steps."""
    import mujoco
    model, data = world.model, world.data
    nsub = world.substeps
    total = 50 * nsub

    def one_call():
        for _ in range(episodes):
            mujoco.mj_resetData(model, data)
            mujoco.mj_step(model, data, total)

    def fifty_calls():
        step = mujoco.mj_step
        for _ in range(episodes):
            mujoco.mj_resetData(model, data)
            for _ in range(50):
                step(model, data, nsub)

    out = {}
    for key, fn in (("floor_one_call", one_call), ("floor_50_calls", fifty_calls)):
        wall, cpu = _best(fn, repeats)
        out[key] = {"episodes_per_s": episodes / wall, "cpu_episodes_per_s": episodes / cpu}
    world.reset()
    return out


def episodes_physics(world, M: np.ndarray, repeats: int) -> dict:
    """The physics of episodes M alone: their commands (clipped as ``execute`` clips them)
    through every physics step from rest, all of them in one ``mujoco.rollout`` call."""
    import mujoco
    import mujoco.rollout
    model, data = world.model, world.data
    ctrl = world.actuator_commands(np.clip(M, world.spec.motor_low, world.spec.motor_high))
    controls = np.ascontiguousarray(np.repeat(ctrl, world.substeps, axis=1))      # (n, 50 x substeps, nu)
    world.reset()
    full = mujoco.mjtState.mjSTATE_FULLPHYSICS.value
    state0 = np.empty((1, mujoco.mj_stateSize(model, full)))
    mujoco.mj_getState(model, data, state0[0], full)
    state0 = np.repeat(state0, len(M), axis=0)
    pool, models = mujoco.rollout.Rollout(nthread=0), [model] * len(M)      # one model per episode

    def native():
        pool.rollout_.rollout(models, [data], controls.shape[1], mujoco.mjtState.mjSTATE_CTRL.value,
                              state0, None, controls, None, None, None)

    wall, cpu = _best(native, repeats)
    world.reset()
    return {"episodes_per_s": len(M) / wall, "cpu_episodes_per_s": len(M) / cpu, "episodes": len(M)}


def run(args) -> dict:
    from .. import envs
    n = int(getattr(args, "world_episodes", 1000))
    n_kin = int(getattr(args, "world_kinematic_episodes", 20000))
    repeats = int(getattr(args, "world_repeats", 3))
    world = envs.load("planar_tools")
    kinematic = envs.load("planar_tools_kinematic")
    rng = np.random.default_rng(0)
    M = rng.uniform(-1.0, 1.0, (n, world.motor_dim))
    _, moving = search_episodes(kinematic, 0, n)
    results: dict[str, dict] = {}

    def record(key, label, episodes, fn):
        wall, cpu = _best(fn, repeats)
        row = {"episodes_per_s": episodes / wall, "cpu_episodes_per_s": episodes / cpu,
               "episodes": episodes}
        results[key] = row
        print(f"{label:58s} {row['episodes_per_s']:9.0f} episodes/s  "
              f"({row['cpu_episodes_per_s']:.0f} per CPU second, best of {repeats} x {episodes})", flush=True)

    record("mujoco_execute_random", "MuJoCo world, execute(m) one per call, random m", n,
           lambda: [world.execute(m) for m in M])
    record("mujoco_execute_ball_moving", "MuJoCo world, execute(m) one per call, ball-moving m",
           len(moving), lambda: [world.execute(m) for m in moving])
    record("mujoco_execute_batch_random", "MuJoCo world, execute_batch(M), random m", n,
           lambda: world.execute_batch(M))
    fast = envs.load("planar_tools_fast")
    record("fast_execute_random", "planar_tools_fast, execute(m) one per call, random m", n,
           lambda: [fast.execute(m) for m in M])
    record("fast_execute_ball_moving", "planar_tools_fast, execute(m) one per call, ball-moving m",
           len(moving), lambda: [fast.execute(m) for m in moving])
    M_kin = rng.uniform(-1.0, 1.0, (n_kin, world.motor_dim))
    record("kinematic_execute_batch_random", "kinematic world, execute_batch(M), random m", n_kin,
           lambda: kinematic.execute_batch(M_kin))
    record("kinematic_execute_random", "kinematic world, execute(m) one per call, random m", n,
           lambda: [kinematic.execute(m) for m in M])
    floor = physics_floor(world, n, repeats)
    for key, label in (("floor_one_call", f"raw physics floor: 1 x mj_step({50 * world.substeps}) per episode"),
                       ("floor_50_calls", f"raw physics floor: 50 x mj_step({world.substeps}) per episode")):
        row = floor[key]
        results[key] = row
        print(f"{label:58s} {row['episodes_per_s']:9.0f} episodes/s  "
              f"({row['cpu_episodes_per_s']:.0f} per CPU second, best of {repeats} x {n})", flush=True)
    results["episodes_physics"] = row = episodes_physics(world, M, repeats)
    print(f"{'the random episodes physics alone, 1 mujoco.rollout call':58s} {row['episodes_per_s']:9.0f} "
          f"episodes/s  ({row['cpu_episodes_per_s']:.0f} per CPU second, best of {repeats} x {n})", flush=True)
    # the speed table's first figure (docs/speed.md): the learner's path (one execute per call) as a share of the
    # fastest way this same run found to do the same physics steps
    floor_rate = max(floor["floor_one_call"]["episodes_per_s"], floor["floor_50_calls"]["episodes_per_s"])
    share = results["mujoco_execute_random"]["episodes_per_s"] / floor_rate
    results["mujoco_share_of_floor"] = {"share": share, "floor_episodes_per_s": floor_rate}
    print(f"{'MuJoCo execute(m), random m, as a share of the floor':58s} {100 * share:8.1f} %", flush=True)
    own = results["mujoco_execute_random"]["episodes_per_s"] / row["episodes_per_s"]
    results["mujoco_share_of_episodes_physics"] = {"share": own}
    print(f"{'MuJoCo execute(m), random m, as a share of its own physics':58s} {100 * own:8.1f} %", flush=True)
    results["mujoco_substeps"] = {"substeps": world.substeps, "timestep": float(world.model.opt.timestep)}
    return results
