#!/usr/bin/env bash
# Rebuild the 3-D gallery (docs/arm3d.md): one H-P-AMB trial in the arm3d_tools world
# (seed 0, 24 100 iterations: its first ball in a box is iteration 24101), then its first
# grasp, first moved ball and first ball in a box, rendered off-screen (EGL) from the
# model's oblique 'view' camera. About 2 minutes on 2 cores.
# The trial file goes to a temporary folder; only the pictures are kept here.
set -euo pipefail
cd "$(dirname "$0")/.."
BIN=${BIN:-.venv/bin}
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
TRIAL=$TMP/arm3d_h-p-amb_seed0.npz
"$BIN/hacob-mj" trial --env arm3d_tools --condition H-P-AMB --iterations 24100 --seed 0 \
    --out "$TRIAL" --no-progress
"$BIN/hacob-mj" render --trial "$TRIAL" --event first-grasp --out renders/arm3d_first_grasp.png
"$BIN/hacob-mj" render --trial "$TRIAL" --event first-ball --out renders/arm3d_first_ball.png
"$BIN/hacob-mj" render --trial "$TRIAL" --event first-box --out renders/arm3d_first_box.png
"$BIN/hacob-mj" render --trial "$TRIAL" --event first-ball --out renders/arm3d_first_ball.gif --width 240 --height 240
