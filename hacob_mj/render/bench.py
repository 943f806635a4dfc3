"""How fast episodes render off-screen: frames per second at a given size.

A ``hacob-mj bench`` section (``hacob_mj/bench/render.py`` re-exports it: ``hacob-mj bench
render``), also runnable alone: ``python -m hacob_mj.render.bench [--render-size 480] [--render-frames 100]``.
Each figure is the best of ``--render-repeats`` runs (the least disturbed by other work on
the machine). ``render_fps`` counts only ``update_scene`` + ``render`` of one state;
``episode_fps`` a whole 50-step episode rendered at every step, physics included.
"""
from __future__ import annotations

import argparse
import time

# a ball-moving episode of the planar world (the arm sweeps, a stick carries the ball)
M_DEMO = [0.25, -0.58, -0.39, 0.14, -0.07, -0.91, -0.38, 0.14, 0.62, -0.62, -0.53, -0.16]


def add_arguments(p) -> None:
    p.add_argument("--render-size", type=int, default=480, help="render: square frame size (default 480)")
    p.add_argument("--render-frames", type=int, default=100, help="render: frames per timing (default 100)")
    p.add_argument("--render-repeats", type=int, default=3, help="render: timings, best kept (default 3)")


def _best(fn, repeats: int) -> float:
    best = float("inf")
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best


def run(args) -> dict:
    from .backend import ensure_backend

    backend = ensure_backend()
    import mujoco
    import numpy as np

    from .. import envs
    from . import filmstrip
    from .episode import EpisodeRenderer, record_episode
    from .video import encode_video

    # defaults too, for a bench command that did not register add_arguments
    size = getattr(args, "render_size", 480)
    n = getattr(args, "render_frames", 100)
    repeats = getattr(args, "render_repeats", 3)
    world = envs.load("planar_tools")       # M_DEMO is one of its episodes
    with EpisodeRenderer(world.model, size, size) as renderer:
        record_episode(world, M_DEMO, renderer, steps=[25])        # warm up; leaves a mid-movement state
        mujoco.mj_forward(world.model, world.data)

        def frames_only():
            for _ in range(n):
                renderer.render(world.data)

        t_render = _best(frames_only, repeats)
        t_episode = _best(lambda: record_episode(world, M_DEMO, renderer), repeats)
        t_physics = _best(lambda: world.run_episode(np.asarray(M_DEMO)), repeats)
        rec = record_episode(world, M_DEMO, renderer)
    t_strip = _best(lambda: filmstrip(world, M_DEMO, size, size), repeats)
    t_gif = _best(lambda: encode_video(rec.frames, ".gif", 25), 1)
    t_mp4 = _best(lambda: encode_video(rec.frames, ".mp4", 25), 1)
    out = {
        "backend": backend, "size": size, "frames": n,
        "render_fps": n / t_render,
        "episode_fps": 50 / t_episode,
        "episode_s": t_episode,
        "episode_physics_only_s": t_physics,
        "filmstrip_s": t_strip,
        "gif_encode_s": t_gif,
        "mp4_encode_s": t_mp4,
    }
    print(f"  MUJOCO_GL={backend}, {size}x{size}, best of {repeats}")
    print(f"  render only: {out['render_fps']:.1f} frames/s ({n} frames of one state)")
    print(f"  episode, a frame at every step: {out['episode_fps']:.1f} frames/s "
          f"({t_episode:.2f} s for 50 steps; the physics alone {t_physics * 1000:.1f} ms)")
    print(f"  filmstrip (3 panels, 4 ghosts each, with its own renderer): {t_strip:.2f} s")
    print(f"  encoding 50 frames: gif {t_gif:.2f} s, mp4 {t_mp4:.2f} s")
    return out


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="python -m hacob_mj.render.bench", description=__doc__.splitlines()[0])
    add_arguments(p)
    run(p.parse_args(argv))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
