"""Off-screen rendering: the pixels show what the simulation did.

Everything renders through MuJoCo's EGL back end on the CPU (Mesa's llvmpipe): the ball's
yellow pixels are where the ball is (its simulated position projected with the camera),
a grasped stick moves with the arm from frame to frame, and the filmstrip shows the
three key poses with their faded predecessors. The episodes are fixed motor vectors;
each test first checks that the episode does what it is meant to (grasp, move the ball),
so a change of the world fails loudly here rather than silently testing nothing.
"""
from __future__ import annotations

import os

from hacob_mj.render.backend import ensure_backend

BACKEND = ensure_backend()  # before anything imports mujoco

import imageio.v3 as iio  # noqa: E402
import mujoco  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

from hacob_mj import cli, envs  # noqa: E402
from hacob_mj.analysis.behaviour import OBJECT, STICK, behaviour  # noqa: E402
from hacob_mj.trial_log import TrialLog  # noqa: E402
from hacob_mj.render import KEY_STEPS, CameraSpec, backend, filmstrip, frames  # noqa: E402
from hacob_mj.render.episode import GHOST_DEPTH, EpisodeRenderer, ghost_schedule, record_episode  # noqa: E402
from hacob_mj.render.filmstrip import GAP, panel_slices  # noqa: E402
from hacob_mj.render.replay import event_mask, find_event  # noqa: E402
from hacob_mj.render.video import encode_video  # noqa: E402

# found by scanning random motor vectors with the kinematic world; checked below
M_HAND = [0.1, 0.2, -0.3, 0.1, 0.0, 0.2, -0.1, 0.3, 0.2, -0.2, 0.1, 0.3]
M_GRASP = [0.31, -0.46, 0.26, 0.59, 0.13, -0.84, 0.48, -0.56, -0.06, -0.38, 0.71, -0.72]
M_BALL = [-0.48, -0.98, -0.06, 0.0, -0.51, -0.73, 0.45, -0.36, 0.49, 0.38, 0.04, -0.04]
SIZE = 320


@pytest.fixture(scope="module")
def world():
    return envs.load("planar_tools")


@pytest.fixture(scope="module")
def grasp(world):
    return frames(world, M_GRASP, SIZE, SIZE)


@pytest.fixture(scope="module")
def ball(world):
    return frames(world, M_BALL, SIZE, SIZE)


def geom_id(world, name):
    return mujoco.mj_name2id(world.model, mujoco.mjtObj.mjOBJ_GEOM, name)


def yellow(img):
    r, g, b = (img[..., i].astype(int) for i in range(3))
    return (r > 140) & (g > 0.7 * r) & (b < 0.4 * r)   # shaded edges included, boxes not


def blue(img):
    r, g, b = (img[..., i].astype(int) for i in range(3))
    return (b > 120) & (b > r + 60) & (b > g + 30)


def grey(img):
    """Unsaturated pixels: the arm and its faded ghosts (not the floor: see the bounds)."""
    img = img.astype(int)
    return img.max(axis=-1) - img.min(axis=-1) < 12


def centroid(mask):
    rows, cols = np.nonzero(mask)
    return np.array([cols.mean() + 0.5, rows.mean() + 0.5])


def at(img, xy):
    return img[int(xy[1]), int(xy[0])].astype(int)


def behaviour_of(world, s):
    return int(behaviour(np.asarray(s)[None], world.spec.behaviour)[0])


# ---------------------------------------------------------------- back end

def test_renders_through_egl_here():
    if os.environ.get("MUJOCO_GL", "egl") == "egl":
        assert BACKEND == "egl"
    assert backend.probe("egl") is None


def test_backend_falls_back_to_osmesa_then_explains(monkeypatch):
    monkeypatch.setattr(backend, "_chosen", None)
    monkeypatch.setattr(backend, "_mujoco_gl_at_import", lambda: None)
    monkeypatch.delenv("MUJOCO_GL", raising=False)
    tried = []
    monkeypatch.setattr(backend, "probe", lambda b: tried.append(b) or (None if b == "osmesa" else "no EGL display"))
    assert backend.ensure_backend() == "osmesa"
    assert tried == ["egl", "osmesa"] and os.environ["MUJOCO_GL"] == "osmesa"

    monkeypatch.setattr(backend, "_chosen", None)
    monkeypatch.delenv("MUJOCO_GL", raising=False)
    monkeypatch.setattr(backend, "probe", lambda b: f"{b} is broken")
    with pytest.raises(backend.RenderBackendError, match="egl: egl is broken; osmesa: osmesa is broken.*libegl1"):
        backend.ensure_backend()
    assert "MUJOCO_GL" not in os.environ


def test_probe_reports_why_a_backend_fails():
    reason = backend.probe("no-such-backend")
    assert reason is not None and "MUJOCO_GL" in reason


def test_backend_refuses_mujoco_imported_on_screen(monkeypatch):
    monkeypatch.setattr(backend, "_chosen", None)
    monkeypatch.setattr(backend, "_mujoco_gl_at_import", lambda: "")
    with pytest.raises(backend.RenderBackendError, match="set MUJOCO_GL=egl"):
        backend.ensure_backend()


# ---------------------------------------------------------------- content

def test_rendering_leaves_the_episode_unchanged(world, ball):
    assert ball.frames.shape == (50, SIZE, SIZE, 3) and ball.frames.dtype == np.uint8
    np.testing.assert_array_equal(ball.episode["outcome"], world.execute(M_BALL))


def test_ball_pixels_are_where_the_ball_is(world, ball):
    assert behaviour_of(world, ball.episode["outcome"]) == OBJECT
    g = geom_id(world, "ball")
    radius = world.model.geom_size[g][0]
    centres = []
    for k, step in enumerate(ball.steps):
        view, img = ball.views[k], ball.frames[k]
        centre = ball.geom_xpos[step - 1, g]
        np.testing.assert_allclose(centre[:2], ball.episode["ball"][step - 1], atol=1e-9)
        px = view.project(centre[None])[0]
        r_px = np.linalg.norm(view.project((centre + [radius, 0, 0])[None])[0] - px)
        mask = yellow(img)
        assert abs(mask.sum() / (np.pi * r_px**2) - 1) < 0.2, (step, mask.sum(), r_px)
        assert np.linalg.norm(centroid(mask) - px) < 1.0, step
        rows, cols = np.nonzero(mask)
        assert np.hypot(cols + 0.5 - px[0], rows + 0.5 - px[1]).max() < r_px + 2, step
        centres.append(px)
    travel = np.linalg.norm(np.diff(centres, axis=0), axis=1).sum()
    assert travel > 40  # it really moved across the image


def test_ball_pixels_from_a_free_camera(world):
    cam = CameraSpec(lookat=(0.0, 0.5, 0.0), distance=4.5, azimuth=60.0, elevation=-55.0)
    with EpisodeRenderer(world.model, 240, 200, cam) as r:
        rec = record_episode(world, M_BALL, r, steps=(1, 50))
    g = geom_id(world, "ball")
    px = [rec.views[k].project(rec.geom_xpos[s - 1, g][None])[0] for k, s in enumerate(rec.steps)]
    for k in range(2):
        assert np.linalg.norm(centroid(yellow(rec.frames[k])) - px[k]) < 1.5
    assert np.linalg.norm(px[1] - px[0]) > 20


def test_grasped_stick_moves_with_the_arm(world, grasp):
    assert behaviour_of(world, grasp.episode["outcome"]) == STICK
    held = np.flatnonzero(grasp.episode["held"][:, 0]) + 1    # 1-based steps holding stick 1
    assert held.size >= 10 and held[-1] == 50
    g = geom_id(world, "stick1")
    stick_body = mujoco.mj_name2id(world.model, mujoco.mjtObj.mjOBJ_BODY, "stick1")
    before = [1, held[0] - 1]
    during = [held[0] + 1, (held[0] + 50) // 2, 50]
    seen = {}
    for step in before + during:
        view, img = grasp.views[step - 1], grasp.frames[step - 1]
        mask = blue(img)
        assert mask.sum() > 60, step
        seen[step] = centroid(mask)
        assert np.linalg.norm(seen[step] - view.project(grasp.geom_xpos[step - 1, g][None])[0]) < 3.0, step
    # at rest before the grasp, then carried: the stick's pixels go where the hand goes
    assert np.linalg.norm(seen[before[1]] - seen[before[0]]) < 2.0   # (the hand covers a bit)
    for a, b in zip(during, during[1:]):
        assert np.linalg.norm(seen[b] - seen[a]) > 5, (a, b)
        for step in (a, b):
            view = grasp.views[step - 1]
            hand = view.project(np.r_[grasp.episode["hand"][step - 1], 0.0][None])[0]
            handle = view.project(grasp.body_xpos[step - 1, stick_body][None])[0]
            assert np.linalg.norm(hand - handle) < 1.0
            # the blue stick starts at the gripper: blue pixels within a few pixels of it
            rows, cols = np.nonzero(blue(grasp.frames[step - 1]))
            assert np.hypot(cols + 0.5 - hand[0], rows + 0.5 - hand[1]).min() < 8


def test_filmstrip_has_the_three_poses_with_faded_ghosts(world, grasp):
    strip, rec = filmstrip(world, M_GRASP, SIZE, SIZE)
    assert strip.shape == (SIZE, 3 * SIZE + 2 * GAP, 3)
    assert list(rec.steps) == list(KEY_STEPS)
    panels = [strip[:, sl] for sl in panel_slices(strip.shape[1], 3)]
    seg = [geom_id(world, n) for n in ("segment1", "segment2", "segment3")]
    label_rows = SIZE // 10
    hands = []
    for k, (panel, step, ghosts) in enumerate(zip(panels, rec.steps, rec.ghost_steps)):
        view = rec.views[k]
        plain = grasp.frames[step - 1]     # the same step without ghosts
        # the key pose: the arm (dark grey; the gripper's lighter grey where the hand lies
        # over a segment) at the projected middle of every segment
        for gid in seg:
            xy = view.project(rec.geom_xpos[step - 1, gid][None])[0]
            value = at(panel, xy)
            assert value.max() < 125 and value.max() - value.min() < 12, (step, gid, value)
        hands.append(view.project(np.r_[rec.episode["hand"][step - 1], 0.0][None])[0])
        # the key pose is drawn over its ghosts: every dark arm pixel of the plain frame
        dark = grey(plain) & (plain.max(axis=-1) < 90)
        dark[:label_rows] = False
        assert dark.sum() > 100
        assert (panel[dark].max(axis=-1) < 100).mean() > 0.97
        # the ghosts: faded grey (lighter than the arm, darker than the floor) where an
        # earlier pose's segment was, and only where something moved
        assert ghosts and ghosts[-1] < step
        faded = 0
        checked = 0
        shift = view.forward * GHOST_DEPTH * world.model.stat.extent   # ghosts are drawn behind
        for gstep in ghosts:
            for gid in seg[1:]:
                xy = view.project((rec.geom_xpos[gstep - 1, gid] + shift)[None])[0]
                key_xy = view.project(rec.geom_xpos[step - 1, gid][None])[0]
                if np.linalg.norm(xy - key_xy) < 10 or xy[1] < label_rows:
                    continue
                checked += 1
                value, before = at(panel, xy), at(plain, xy)
                faded += bool(np.any(value != before) and 100 < value.mean() < 215)
        assert checked >= 2 and faded >= 0.75 * checked, (step, faded, checked)
        changed = np.any(panel != plain, axis=-1)
        changed[:label_rows] = False
        assert changed.any()
    # three different poses
    for a in range(3):
        for b in range(a + 1, 3):
            assert np.linalg.norm(hands[a] - hands[b]) > 15


def test_ghost_schedule_spaces_poses_between_key_steps():
    assert ghost_schedule((17, 33, 50), 4) == [(1, 5, 9, 13), (17, 21, 25, 29), (33, 37, 42, 46)]
    assert ghost_schedule((17, 33, 50), 0) == [(), (), ()]
    assert ghost_schedule((1, 2), 3) == [(), (1,)]


def test_bad_render_settings_are_refused(world):
    with pytest.raises(ValueError, match="width"):
        EpisodeRenderer(world.model, 8, 100)
    with pytest.raises(KeyError, match="no camera 'side'.*top"):
        EpisodeRenderer(world.model, 64, 64, CameraSpec(name="side"))
    with pytest.raises(ValueError, match="not both"):
        EpisodeRenderer(world.model, 64, 64, CameraSpec(name="top", azimuth=3.0))
    with EpisodeRenderer(world.model, 64, 64) as r:
        with pytest.raises(ValueError, match="1-based"):
            record_episode(world, M_HAND, r, steps=(0, 10))
        with pytest.raises(ValueError, match="increasing"):
            record_episode(world, M_HAND, r, steps=(20, 10))


# ---------------------------------------------------------------- files and the command

def test_video_encoders_round_trip(tmp_path):
    clip = np.zeros((6, 48, 64, 3), dtype=np.uint8)
    for i in range(6):
        clip[i, :, i * 10:i * 10 + 10] = (255, 220, 0)
    gif = tmp_path / "a.gif"
    gif.write_bytes(encode_video(clip, ".gif", 25))
    back = iio.imread(gif, index=None)
    assert back.shape[:3] == (6, 48, 64)
    assert np.all(yellow(back[3, :, 30:40])) and not yellow(back[3, :, 40:]).any()
    mp4 = tmp_path / "a.mp4"
    mp4.write_bytes(encode_video(clip, ".mp4", 25))
    back = iio.imread(mp4, plugin="FFMPEG", index=None)
    assert back.shape == (6, 48, 64, 3)
    assert yellow(back[3, 8:40, 32:38]).mean() > 0.9 and not yellow(back[3, :, 46:]).any()
    with pytest.raises(ValueError, match="even"):
        encode_video(clip[:, :47], ".mp4", 25)
    with pytest.raises(ValueError, match="unknown video format"):
        encode_video(clip, ".avi", 25)


def run_cli(args, capsys):
    rc = cli.main(["render", *args])
    out = capsys.readouterr()
    return rc, out.out, out.err


def test_command_writes_filmstrip_gif_and_mp4(tmp_path, capsys):
    motor = [str(v) for v in M_BALL]
    rc, out, err = run_cli(["--motor", *motor, "--out", str(tmp_path / "e.png"), "--width", "160",
                            "--height", "120"], capsys)
    assert rc == 0, err
    assert "filmstrip of steps 17, 33, 50" in out and "MUJOCO_GL=" in out
    assert iio.imread(tmp_path / "e.png").shape == (120, 3 * 160 + 2 * GAP, 3)
    for suffix in (".gif", ".mp4"):
        rc, out, err = run_cli(["--motor", *motor, "--out", str(tmp_path / f"e{suffix}"),
                                "--width", "160", "--height", "160"], capsys)
        assert rc == 0, err
        assert "50 frames at 25 fps" in out
        video = iio.imread(tmp_path / f"e{suffix}", index=None, **({"plugin": "FFMPEG"} if suffix == ".mp4" else {}))
        assert video.shape[:3] == (50, 160, 160)
        assert yellow(video[..., :3]).any(axis=(1, 2)).all()  # the ball is in every frame


@pytest.fixture(scope="module")
def trial_file(tmp_path_factory):
    """A small trial of the kinematic world: hand, hand, grasp, ball (replayed in MuJoCo)."""
    kin = envs.load("planar_tools_kinematic")
    m = np.array([M_HAND, M_HAND, M_GRASP, M_BALL])
    s = kin.execute_batch(m)
    n = len(m)
    log = TrialLog(m=m, s=s, babbling_module=np.full(n, -1), interests=np.zeros((n, 6)),
                   tool_iteration=np.zeros(0), tool_goal=np.zeros((0, 2)), tool_choice=np.zeros(0),
                   meta={"env": "planar_tools_kinematic", "condition": "F-RmB", "seed": 0,
                         "iterations": n, "bootstrap": 0})
    return log.save(tmp_path_factory.mktemp("trial") / "t.npz"), s


def test_events_are_found_with_the_worlds_rule(trial_file):
    _, s = trial_file
    spec = envs.spec("planar_tools_kinematic")
    assert find_event(s, spec, "first-grasp") == 2
    assert find_event(s, spec, "first-ball") == 3
    assert not event_mask(s, spec, "first-box").any()
    with pytest.raises(ValueError, match="'first-box'.*never happens in the 4 iterations"):
        find_event(s, spec, "first-box")
    with pytest.raises(ValueError, match="unknown event"):
        find_event(s, spec, "first-goal")


def test_command_replays_trial_events_and_iterations(tmp_path, capsys, trial_file):
    path, _ = trial_file
    small = ["--width", "64", "--height", "64"]
    rc, out, err = run_cli(["--trial", str(path), "--event", "first-grasp", "--out",
                            str(tmp_path / "g.png"), *small], capsys)
    assert rc == 0, err
    assert "iteration 2 of" in out and "first-grasp" in out and "world planar_tools," in out
    rc, out, err = run_cli(["--motor", *map(str, M_GRASP), "--out", str(tmp_path / "m.png"), *small], capsys)
    assert rc == 0, err
    np.testing.assert_array_equal(iio.imread(tmp_path / "g.png"), iio.imread(tmp_path / "m.png"))
    rc, out, err = run_cli(["--trial", str(path), "--iteration", "3", "--out", str(tmp_path / "b.png"), *small], capsys)
    assert rc == 0 and "behaviour 'object'" in out, err

    rc, out, err = run_cli(["--trial", str(path), "--event", "first-box", "--out", str(tmp_path / "x.png")], capsys)
    assert rc == 2 and "never happens" in err
    rc, out, err = run_cli(["--trial", str(path), "--iteration", "4", "--out", str(tmp_path / "x.png")], capsys)
    assert rc == 2 and "iteration 4 is not in this trial" in err and "0..3" in err
    rc, out, err = run_cli(["--trial", str(path), "--out", str(tmp_path / "x.png")], capsys)
    assert rc == 2 and "--iteration K or --event" in err
    assert not (tmp_path / "x.png").exists()


def test_command_refuses_bad_arguments(tmp_path, capsys):
    out_png = str(tmp_path / "x.png")
    rc, _, err = run_cli(["--motor", "0.1", "0.2", "--out", out_png], capsys)
    assert rc == 2 and "takes 12 motor numbers; got 2" in err
    rc, _, err = run_cli(["--motor", *["0"] * 12, "--out", str(tmp_path / "x.jpg")], capsys)
    assert rc == 2 and "unknown format '.jpg'" in err
    rc, _, err = run_cli(["--motor", *["0"] * 12, "--out", str(tmp_path / "x.gif"), "--steps", "3"], capsys)
    assert rc == 2 and "filmstrip" in err
    rc, _, err = run_cli(["--motor", *["0"] * 12, "--out", str(tmp_path / "x.mp4"), "--width", "101"], capsys)
    assert rc == 2 and "even width and height; got 101x480" in err
    rc, _, err = run_cli(["--motor", *["0"] * 12, "--out", out_png, "--steps", "60"], capsys)
    assert rc == 2 and "1-based" in err
    for bad in ("nan", "inf"):   # refused, as execute refuses them, not clipped
        rc, _, err = run_cli(["--motor", *["0"] * 11, bad, "--out", out_png], capsys)
        assert rc == 2 and "--motor values must be finite" in err, bad
    (tmp_path / "folder.png").mkdir()
    rc, _, err = run_cli(["--motor", *["0"] * 12, "--out", str(tmp_path / "folder.png")], capsys)
    assert rc == 2 and "is a folder" in err
    rc, _, err = run_cli(["--trial", str(tmp_path / "none.npz"), "--iteration", "0", "--out", out_png], capsys)
    assert rc == 2 and "no trial file" in err
    rc, _, err = run_cli(["--motor", *["0"] * 12, "--world", "planar_tools_kinematic", "--out", out_png], capsys)
    assert rc == 2 and "not simulated in MuJoCo" in err
    assert not (tmp_path / "x.png").exists()


def test_render_bench_reports_its_figures():
    from argparse import Namespace

    from hacob_mj.render import bench

    out = bench.run(Namespace(render_size=32, render_frames=3, render_repeats=1))
    assert out["backend"] == BACKEND and out["size"] == 32
    assert out["render_fps"] > 0 and out["episode_fps"] > 0 and out["filmstrip_s"] > 0
