#!/usr/bin/env bash
# Rebuild the gallery: one H-P-AMB trial in the MuJoCo world, then its first grasp, first
# moved ball and first ball in a box, rendered off-screen (EGL). About 20 s on 2 cores.
# The trial file goes to a temporary folder; only the pictures are kept here.
set -euo pipefail
cd "$(dirname "$0")/.."
BIN=${BIN:-.venv/bin}
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
TRIAL=$TMP/h-p-amb_seed3.npz
"$BIN/hacob-mj" trial --env planar_tools --condition H-P-AMB --iterations 6000 --seed 3 \
    --out "$TRIAL" --no-progress
"$BIN/hacob-mj" render --trial "$TRIAL" --event first-grasp --out renders/first_grasp.png
"$BIN/hacob-mj" render --trial "$TRIAL" --event first-ball --out renders/first_ball.png
"$BIN/hacob-mj" render --trial "$TRIAL" --event first-box --out renders/first_box.png
"$BIN/hacob-mj" render --trial "$TRIAL" --event first-box --out renders/first_box.gif --width 240 --height 240
