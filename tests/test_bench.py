"""`hacob-mj bench world` reports its figures (share of the floor included), and
scripts/bench_compare.py reads and compares bench JSON as it says."""
from argparse import Namespace

import numpy as np
import pytest
from scripts_path import load_script


def test_world_bench_reports_the_share_of_its_own_floor():
    from hacob_mj.bench import world
    out = world.run(Namespace(world_episodes=6, world_kinematic_episodes=50, world_repeats=1))
    for key in ("mujoco_execute_random", "mujoco_execute_ball_moving", "fast_execute_random",
                "fast_execute_ball_moving", "kinematic_execute_random", "floor_one_call", "floor_50_calls"):
        assert out[key]["episodes_per_s"] > 0, key
    floor = max(out["floor_one_call"]["episodes_per_s"], out["floor_50_calls"]["episodes_per_s"])
    share = out["mujoco_share_of_floor"]
    assert share["floor_episodes_per_s"] == floor
    assert share["share"] == pytest.approx(out["mujoco_execute_random"]["episodes_per_s"] / floor)
    own = out["mujoco_execute_random"]["episodes_per_s"] / out["episodes_physics"]["episodes_per_s"]
    assert out["mujoco_share_of_episodes_physics"]["share"] == pytest.approx(own)


def test_compare_keeps_the_best_round_per_side_and_divides():
    c = load_script("bench_compare")
    world = lambda rate, ms: {"world": {"mujoco_execute_random": {"episodes_per_s": rate, "episodes": 9},
                                        "mujoco_substeps": {"substeps": 3}},
                              "learner": {"F-RGB@100000": {"mean_ms": ms, "median_ms": 0.0}}}
    trial = lambda s, rss: {"trial": {"env": "w", "condition": "c", "wall_time_s": s, "peak_rss_mib": rss}}
    assert c.best([world(100.0, 2.0), world(150.0, 3.0)]) == {
        "world mujoco_execute_random: episodes_per_s": 150.0, "learner F-RGB@100000: mean_ms": 2.0}
    text = c.table([([world(100.0, 2.0)], [world(200.0, 1.0)]), ([trial(60.0, 250.0)], [trial(30.0, 240.0)])], "abc")
    rows = text.strip().splitlines()
    assert rows[0] == "| figure | abc | this tree | after / before |"
    assert "| world mujoco_execute_random: episodes_per_s | 100 | 200 | 2.00 |" in rows
    assert "| learner F-RGB@100000: mean_ms | 2 | 1 | 0.50 |" in rows
    assert "| trial c on w: seconds | 60 | 30 | 0.50 |" in rows
    assert "| trial c on w: peak RSS MiB | 250 | 240 | 0.96 |" in rows


def test_compare_pairs_a_renamed_world_with_the_base_s():
    c = load_script("bench_compare")
    renames = {"w": "w_pydmps2014"}
    assert c.this_tree_args("trial --trial-env w --trial-condition c", renames) == \
        "trial --trial-env w_pydmps2014 --trial-condition c"
    assert c.this_tree_args("trial --trial-env w2 --trial-condition c", renames) == "trial --trial-env w2 --trial-condition c"
    trial = lambda env, s: {"trial": {"env": env, "condition": "c", "wall_time_s": s, "peak_rss_mib": 1.0}}
    rows = c.table([([trial("w", 60.0)], [trial("w_pydmps2014", 30.0)])], "abc", renames).splitlines()
    assert "| trial c on w: seconds | 60 | 30 | 0.50 |" in rows
    assert not [r for r in rows if "pydmps2014" in r]


def test_the_parts_script_times_each_part_of_an_episode_and_of_the_late_scoring():
    parts = load_script("bench_parts")
    us = parts.episode_parts(1, episodes=8, sticks=3)
    assert len(us) == 6 and all(v > 0 for v in us.values())
    scoring = parts.scoring_parts(1, goals=600)
    assert scoring["whole_s"] > 0 and scoring["per_goal_us"] > 0
    assert sorted(parts.tree_parts(1, points=100)) == [(2, 1), (2, 21), (6, 1), (6, 21)]


def test_the_late_episodes_script_counts_held_steps_and_steps_holding_the_ball():
    from hacob_mj import envs
    from test_mujoco_world import REGRASP_WITH_BALL
    late = load_script("late_episodes")
    world = envs.load("planar_tools_fast")
    grasp = np.array(REGRASP_WITH_BALL)
    rec = world.run_episode(grasp)
    holding = np.asarray(rec["held"]).any(axis=-1)
    r = late.late_steps(world, np.stack([grasp, grasp]))
    assert r["held"] == holding.sum() > 0 and r["ball_pct"] == 100.0
    assert r["held_with_ball"] == (holding & (np.asarray(rec["caught_by"]) >= 0)).sum() > 0
    open_hand = np.zeros(12)
    open_hand[9:] = 1.0                   # the gripper's DMP held open: nothing is grasped
    assert late.late_steps(world, open_hand[None])["held"] == 0
