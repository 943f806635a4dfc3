"""Why ``planar_tools_fast`` keeps three substeps while a stick is held: the planar MuJoCo
world with every control step at k substeps (the MJCF retimed, deadbeat at 0.04 / k s),
with the MJCF's arm and with the arm 100 times lighter, against the kinematic model; and
``planar_tools_fast`` itself (docs/model.md#the-fast-mujoco-world).

    .venv/bin/python scripts/fast_world_substeps.py

Per world: the share of episodes whose behaviour category is the kinematic model's, and
the largest hand, stick (magnet) and ball errors, on 2 000 random motor vectors (seed 5)
and on the grasping and ball-moving episodes of
``bench.world.search_episodes(kinematic, 300, 100, seed=3)``.
"""
from __future__ import annotations

import sys
import tempfile
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from hacob_mj import envs  # noqa: E402
from hacob_mj.analysis.behaviour import behaviour  # noqa: E402
from hacob_mj.bench.world import search_episodes  # noqa: E402
from hacob_mj.envs import planar_spec as P  # noqa: E402
from hacob_mj.envs.planar_fast import MujocoPlanarFastWorld  # noqa: E402
from hacob_mj.paths import model_path  # noqa: E402

SPANS = {"hand": P.LAYOUT.span("hand_x", "hand_y"), "stick": P.LAYOUT.span("stick1_x", "stick2_y"),
         "ball": P.LAYOUT.span("ball_x", "ball_y")}


def retimed_mjcf(k: int, folder: Path) -> Path:
    """planar_tools.xml at k substeps per control step: timestep 0.04 / k, the deadbeat
    gains of that timestep (arm armature 1, fingers 0.01 with opening 0.02 (g + 1)), the
    welds' k = 1 / h^2, b = 1 / h."""
    h = 0.04 / k
    text = model_path("planar_tools.xml").read_text()
    edits = {
        'timestep="0.013333333333333334"': f'timestep="{h!r}"',
        '<numeric name="hacob_substeps" data="3"/>': f'<numeric name="hacob_substeps" data="{k}"/>',
        'solref="-5625 -75"': f'solref="{-1 / h ** 2!r} {-1 / h!r}"',
        'gainprm="17671.458676442588" biasprm="0 -5625 -75"':
            f'gainprm="{np.pi / h ** 2!r}" biasprm="0 {-1 / h ** 2!r} {-1 / h!r}"',
        'gainprm="1.125" biasprm="1.125 -56.25 -0.75"':
            f'gainprm="{0.0002 / h ** 2!r}" biasprm="{0.0002 / h ** 2!r} {-0.01 / h ** 2!r} {-0.01 / h!r}"',
    }
    for old, new in edits.items():
        if old not in text:
            raise SystemExit(f"planar_tools.xml no longer holds {old!r}: update this script's edits")
        text = text.replace(old, new)
    path = folder / f"planar_tools_{k}.xml"
    path.write_text(text)
    return path


def main() -> int:
    kin = envs.load("planar_tools_kinematic")
    rule = kin.spec.behaviour
    stick, obj = search_episodes(kin, 300, 100, seed=3)
    sets = {"random": np.random.default_rng(5).uniform(-1, 1, (2000, kin.motor_dim)), "grasping": stick,
            "ball-moving": obj}
    ref = {name: kin.execute_batch(M) for name, M in sets.items()}
    print("| world | episodes | n | same category | max hand error | max stick error | max ball error |")
    print("| --- | --- | ---: | ---: | ---: | ---: | ---: |")
    with tempfile.TemporaryDirectory() as tmp:
        worlds = {f"every step at {k} substep(s), arm x {scale:g}":
                  (lambda k=k, scale=scale: MujocoPlanarFastWorld(xml_path=retimed_mjcf(k, Path(tmp)),
                                                                  idle_substeps=k, arm_mass_scale=scale))
                  for k in (3, 2, 1) for scale in (1.0, 0.01)}
        worlds["planar_tools_fast"] = lambda: envs.load("planar_tools_fast")
        for label, make in worlds.items():
            world = make()
            for name, M in sets.items():
                S = world.execute_batch(M)
                same = float((behaviour(S, rule) == behaviour(ref[name], rule)).mean())
                err = {q: float(np.abs(S[:, s] - ref[name][:, s]).max()) for q, s in SPANS.items()}
                print(f"| {label} | {name} | {len(M)} | {100 * same:.2f} % | {err['hand']:.1e} | "
                      f"{err['stick']:.1e} | {err['ball']:.1e} |", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
