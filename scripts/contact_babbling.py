"""Random motor babbling in the contact world beside the magnet world, on the same motor
parameters: the behaviour shares (hand / stick / object, docs/model.md#measures), the cost
of an episode in each (episodes per second, both timed in this one run, chunk by chunk
in turn so that both see the same machine), and a figure of where the ball ends.

    .venv/bin/python scripts/contact_babbling.py [--episodes 20000] [--seed 0] [--out docs] [--json FILE]

Prints the numbers (docs/contact.md quotes them), writes the figure
``contact_babbling.png`` into ``--out`` and, with ``--json``, the numbers as JSON. Each
episode runs through ``World.execute``, the learner's one-episode path.
"""
from __future__ import annotations

import argparse
import json
import os
import platform
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from hacob_mj import envs  # noqa: E402
from hacob_mj.analysis.behaviour import CATEGORIES, behaviour  # noqa: E402
from hacob_mj.envs import planar_contact as C  # noqa: E402
from hacob_mj.envs import planar_spec as P  # noqa: E402

BALL = P.LAYOUT.span("ball_x", "ball_y")
CHUNK = 250


def babble(episodes: int, seed: int, progress: bool = True) -> dict:
    """Outcomes, categories and timings of ``episodes`` uniform random motor vectors."""
    M = np.random.default_rng(seed).uniform(-1.0, 1.0, (episodes, 12))
    worlds = {"planar_tools": envs.load("planar_tools"), "planar_tools_contact": envs.load("planar_tools_contact")}
    out = {name: np.empty((episodes, P.LAYOUT.dim)) for name in worlds}
    seconds = {name: 0.0 for name in worlds}
    settle = np.zeros(episodes, dtype=int)
    contact = worlds["planar_tools_contact"]
    t_start = time.perf_counter()
    for start in range(0, episodes, CHUNK):
        stop = min(start + CHUNK, episodes)
        for name, world in worlds.items():
            t0 = time.perf_counter()
            if world is contact:
                for e in range(start, stop):
                    out[name][e] = world.execute(M[e])
                    settle[e] = world.settle_steps
            else:
                for e in range(start, stop):
                    out[name][e] = world.execute(M[e])
            seconds[name] += time.perf_counter() - t0
        if progress:
            done = stop / episodes
            spent = time.perf_counter() - t_start
            print(f"\r{stop}/{episodes} episodes, {spent:.0f} s, ~{spent / done - spent:.0f} s to go",
                  end="", file=sys.stderr, flush=True)
    if progress:
        print(file=sys.stderr)
    rule = envs.spec("planar_tools").behaviour
    result = {"episodes": episodes, "seed": seed, "platform": platform.platform(), "cpus": os.cpu_count(),
              "load_average_at_end": os.getloadavg()[0], "wall_seconds": time.perf_counter() - t_start,
              "worlds": {}}
    for name in worlds:
        codes = behaviour(out[name], rule)
        moved = np.abs(out[name][:, BALL] - np.array(P.BALL_REST)).max(axis=1) > rule.tolerance
        result["worlds"][name] = {
            "shares_percent": {c: float((codes == k).mean() * 100) for k, c in enumerate(CATEGORIES)},
            "counts": {c: int((codes == k).sum()) for k, c in enumerate(CATEGORIES)},
            "ball_moved": int(moved.sum()),
            "ball_in_a_box": int((out[name][:, P.LAYOUT.index("box")] > 0).sum()),
            "seconds": seconds[name],
            "episodes_per_second": episodes / seconds[name],
        }
    both = result["worlds"]
    result["cost_ratio"] = (both["planar_tools"]["episodes_per_second"]
                            / both["planar_tools_contact"]["episodes_per_second"])
    result["contact_settle_steps"] = {"episodes_that_stepped_on": int((settle > 0).sum()),
                                      "max": int(settle.max()), "limit": C.SETTLE_LIMIT,
                                      "unsettled": int(contact.unsettled)}
    result["ball"] = {name: out[name][:, BALL] for name in worlds}
    return result


def stretched_reach(world) -> float:
    """How far the arm reaches from its base: at rest it is stretched straight up, so the
    farthest extent of its geoms then."""
    model, data = world.model, world.data
    world.reset()
    root = int(model.body_rootid[world.rules.gripper_body])
    base = data.xanchor[int(model.body_jntadr[root])][:2]
    return max(float(np.linalg.norm(data.geom_xpos[g][:2] - base) + model.geom_rbound[g])
               for g in range(model.ngeom) if int(model.body_rootid[model.geom_bodyid[g]]) == root)


def figure(result: dict, path: Path) -> None:
    """The ball's final positions in each world, on the table with its ten boxes."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import Circle, Rectangle

    fig, axes = plt.subplots(1, 2, figsize=(9.5, 4.9), sharex=True, sharey=True)
    for ax, (name, title) in zip(axes, (("planar_tools", "magnet world (planar_tools)"),
                                         ("planar_tools_contact", "contact world (planar_tools_contact)"))):
        for x0, y0, x1, y1 in P.BOXES:
            ax.add_patch(Rectangle((x0, y0), x1 - x0, y1 - y0, color="#a07d50", alpha=0.35, lw=0))
        ax.add_patch(Circle((0, 0), result["reach"], fill=False, ls=":", color="0.5", lw=1))
        ball = result["ball"][name]
        moved = np.abs(ball - np.array(P.BALL_REST)).max(axis=1) > 0.01
        ax.scatter(*ball[moved].T, s=14, color="#e0a800", edgecolor="k", lw=0.4, zorder=3,
                   label=f"ball moved: {moved.sum()} of {len(ball)}")
        ax.plot(*P.BALL_REST, "x", color="k", ms=7, zorder=4, label="ball at rest")
        stats = result["worlds"][name]
        ax.set_title(f"{title}\nstick {stats['shares_percent']['stick']:.2f} %, "
                     f"object {stats['shares_percent']['object']:.3f} %", fontsize=10)
        ax.set_xlim(-2.05, 2.05)
        ax.set_ylim(-1.0, 2.05)
        ax.set_aspect("equal")
        ax.legend(loc="lower center", fontsize=8, frameon=False)
        ax.set_xlabel("x")
    axes[0].set_ylabel("y")
    fig.suptitle(f"Ball's final position, {result['episodes']} random motor vectors (seed {result['seed']}); "
                 "dotted: the arm's reach; outcomes clipped to [-2, 2]", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--episodes", type=int, default=20000)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--out", default="docs", help="folder for contact_babbling.png")
    p.add_argument("--json", help="also write the numbers to this file")
    p.add_argument("--no-progress", action="store_true")
    args = p.parse_args(argv)
    if args.episodes < 1:
        p.error("--episodes must be >= 1")
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    result = babble(args.episodes, args.seed, progress=not args.no_progress)
    result["reach"] = stretched_reach(envs.load("planar_tools_contact"))
    figure(result, out / "contact_babbling.png")
    if args.json:
        numbers = {k: v for k, v in result.items() if k != "ball"}
        numbers["command"] = "scripts/contact_babbling.py " + " ".join(argv if argv is not None else sys.argv[1:])
        Path(args.json).write_text(json.dumps(numbers, indent=2) + "\n")
    for name, stats in result["worlds"].items():
        shares = ", ".join(f"{c} {v:.3f} %" for c, v in stats["shares_percent"].items())
        print(f"{name}: {shares}; ball moved {stats['ball_moved']}, in a box {stats['ball_in_a_box']}; "
              f"{stats['episodes_per_second']:.1f} episodes/s")
    print(f"planar_tools runs {result['cost_ratio']:.1f} x as many episodes per second; contact settling: "
          f"{result['contact_settle_steps']}; {result['wall_seconds']:.0f} s in all, load average at the end "
          f"{result['load_average_at_end']:.2f} on {result['cpus']} CPUs")
    return 0


if __name__ == "__main__":
    sys.exit(main())
