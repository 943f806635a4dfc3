"""``hacob-mj render``: an episode as a Fig. 1-style filmstrip (.png) or a video (.gif/.mp4).

The episode is given by its 12 motor numbers, or taken from a trial file (an iteration,
or the first time something happened). Rendering is off-screen: MUJOCO_GL is set to egl
(osmesa if EGL does not work) unless already set, before mujoco is imported.
"""
from __future__ import annotations

import re
import sys
from pathlib import Path

OUTPUTS = {".png": "filmstrip", ".gif": "video", ".mp4": "video"}
NUMBER = re.compile(r"^-(\d+\.?\d*|\.\d+)(e[-+]?\d+)?$|^-(inf|infinity|nan)$", re.IGNORECASE)
EXIT_NO_BACKEND = 3


def add_parser(sub) -> None:
    from ..render.replay import EVENTS

    p = sub.add_parser(
        "render", help="render an episode off-screen: filmstrip .png, or .gif / .mp4 of every step",
        description="Render one episode off-screen (MuJoCo EGL, else OSMesa). A .png is the paper's "
                    "Fig. 1 view: the arm at steps 17, 33 and 50 with earlier poses faded; a .gif "
                    "or .mp4 shows every step.")
    # '-inf', '-1e-3' are numbers, not options: argparse's own test knows only -1 and -.5
    p._negative_number_matcher = NUMBER
    src = p.add_mutually_exclusive_group(required=True)
    src.add_argument("--motor", type=float, nargs="+", metavar="M",
                     help="the episode's motor parameters (12 numbers in [-1, 1] for the planar world)")
    src.add_argument("--trial", metavar="FILE", help="a trial file (.npz) to replay an episode of")
    which = p.add_mutually_exclusive_group()
    which.add_argument("--iteration", type=int, metavar="K",
                       help="with --trial: the iteration to replay (0-based row, bootstrap included)")
    which.add_argument("--event", choices=sorted(EVENTS),
                       help="with --trial: replay the first iteration where: "
                            + "; ".join(f"{k} = {v}" for k, v in EVENTS.items()))
    p.add_argument("--out", required=True, help="output file: .png (filmstrip), .gif or .mp4")
    p.add_argument("--overwrite", action="store_true", help="replace --out if it exists (default: refuse)")
    p.add_argument("--world", help="MuJoCo world to render in (default: planar_tools, or the "
                                   "trial's world; a kinematic world's MuJoCo twin)")
    p.add_argument("--width", type=int, default=480, help="pixels per frame (default 480)")
    p.add_argument("--height", type=int, default=480, help="pixels per frame (default 480)")
    p.add_argument("--camera", help="a camera of the model (default: its first, the top-down view)")
    p.add_argument("--lookat", type=float, nargs=3, metavar=("X", "Y", "Z"),
                   help="free camera: the point it looks at")
    p.add_argument("--distance", type=float, help="free camera: distance to the look-at point")
    p.add_argument("--azimuth", type=float, help="free camera: azimuth in degrees")
    p.add_argument("--elevation", type=float, help="free camera: elevation in degrees (negative: from above)")
    p.add_argument("--steps", type=int, nargs="+", metavar="T",
                   help="filmstrip: the key steps, 1-based (default 17 33 50, as in the paper)")
    p.add_argument("--ghosts", type=int, default=None,
                   help="filmstrip: faded earlier poses per panel (default 4; 0 for none)")
    p.add_argument("--fps", type=float, default=25.0,
                   help="video frames per second (default 25: one step = 0.04 s, real time)")
    p.set_defaults(func=main)


def _twin(name: str) -> str:
    """The MuJoCo world to replay a trial of world ``name`` in: a kinematic world's twin
    has its name without ``_kinematic`` (same DMP set: ``planar_tools_kinematic_pydmps2014``
    -> ``planar_tools_pydmps2014``), when such a world is registered."""
    from .. import envs
    twin = name.replace("_kinematic", "", 1)
    return twin if twin in envs.names() else name


def _read_input(args):
    """The motor vector, or the trial file, checked: numpy only, so before the back end
    is chosen (and before mujoco is imported)."""
    import numpy as np

    if args.motor is not None:
        if args.iteration is not None or args.event is not None:
            raise ValueError("--iteration and --event go with --trial, not --motor")
        m = np.asarray(args.motor, dtype=float)
        if not np.isfinite(m).all():
            raise ValueError(f"--motor values must be finite (the world refuses NaN and inf); got {args.motor}")
        return m
    from .. import trial_log

    if args.iteration is None and args.event is None:
        raise ValueError("--trial needs --iteration K or --event EVENT")
    path = Path(args.trial)
    if not path.is_file():
        raise FileNotFoundError(f"no trial file {path}")
    trial = trial_log.load(path)             # ValueError naming the file if it is not a trial
    if not trial.meta.get("env"):
        raise ValueError(f"{path}: its meta names no world ('env')")
    return trial


def _episode_source(args, source):
    """(world name, m, description, logged outcome or None) from the arguments."""
    if args.motor is not None:
        return args.world or "planar_tools", source, "the given motor vector", None
    from .. import envs
    from ..render.replay import behaviour_name, check_iteration, find_event

    trial, path = source, Path(args.trial)
    env = trial.meta["env"]
    spec = envs.spec(env)
    if args.event is not None:
        k = find_event(trial.s, spec, args.event)
        what = f"iteration {k} of {path} ({args.event})"
    else:
        k = check_iteration(args.iteration, trial.n)
        what = f"iteration {k} of {path}"
    what += f", behaviour '{behaviour_name(trial.s[k], spec)}'"
    return args.world or _twin(env), trial.m[k].astype(float), what, (spec, trial.s[k])


def main(args) -> int:
    from ..render.backend import RenderBackendError, ensure_backend

    out = Path(args.out)
    kind = OUTPUTS.get(out.suffix.lower())
    if kind is None:
        raise ValueError(f"--out {out}: unknown format {out.suffix!r}; use .png (filmstrip), .gif or .mp4")
    if kind == "video" and (args.steps is not None or args.ghosts is not None):
        raise ValueError("--steps and --ghosts are for a .png filmstrip; a video shows every step")
    if out.suffix.lower() == ".mp4" and (args.width % 2 or args.height % 2):
        raise ValueError(f"an .mp4 (H.264) needs an even width and height; got {args.width}x{args.height}")
    from ..fileio import check_new_files, check_writable
    check_writable(out, "--out")
    check_new_files([out], "--out", overwrite=args.overwrite)
    source = _read_input(args)
    try:
        backend = ensure_backend()     # before anything can import mujoco
        world_name, m, what, logged = _episode_source(args, source)
        return _render(args, out, kind, world_name, m, what, logged, backend)
    except RenderBackendError as err:
        print(f"hacob-mj render: error: {err}", file=sys.stderr)
        return EXIT_NO_BACKEND


def _render(args, out, kind, world_name, m, what, logged, backend) -> int:
    import numpy as np

    from .. import envs
    from ..render import DEFAULT_GHOSTS, KEY_STEPS, CameraSpec, filmstrip, frames, write_png, write_video
    from ..render.replay import behaviour_name

    world = envs.load(world_name)
    if not (hasattr(world, "model") and hasattr(world, "run_episode")):
        raise ValueError(f"world {world_name!r} is not simulated in MuJoCo, so it cannot be "
                         "rendered; pick a MuJoCo world with --world")
    if m.shape != (world.motor_dim,):
        raise ValueError(f"world {world_name!r} takes {world.motor_dim} motor numbers; got {m.size}")
    clipped = np.clip(m, world.spec.motor_low, world.spec.motor_high)
    camera = CameraSpec(name=args.camera, lookat=tuple(args.lookat) if args.lookat else None,
                        distance=args.distance, azimuth=args.azimuth, elevation=args.elevation)
    if kind == "filmstrip":
        ghosts = DEFAULT_GHOSTS if args.ghosts is None else args.ghosts
        if ghosts < 0:
            raise ValueError(f"--ghosts must be >= 0; got {ghosts}")
        image, record = filmstrip(world, clipped, args.width, args.height, camera,
                                  args.steps or KEY_STEPS, ghosts)
        write_png(out, image)
        shown = f"filmstrip of steps {', '.join(map(str, record.steps))}"
    else:
        record = frames(world, clipped, args.width, args.height, camera)
        write_video(out, record.frames, args.fps)
        shown = f"{len(record.frames)} frames at {args.fps:g} fps"
    s = np.asarray(record.episode["outcome"])
    print(f"{out}: {shown}, {args.width}x{args.height}, {what}, world {world_name}, MUJOCO_GL={backend}")
    if not np.array_equal(clipped, m):
        print("note: motor values outside the bounds were clipped, as the world does")
    if logged is not None:
        print("motor: " + " ".join(f"{v:.9g}" for v in m))
        spec, s_logged = logged
        mine, theirs = behaviour_name(s, world.spec), behaviour_name(s_logged, spec)
        if mine != theirs:
            print(f"note: in {world_name} this episode's behaviour is '{mine}'; the trial logged "
                  f"'{theirs}' (trial world {spec.name})")
    return 0
