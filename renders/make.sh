#!/usr/bin/env bash
# Rebuild the gallery: per world, one H-P-AMB trial, then its first grasp, first moved ball
# and first ball in a box, rendered off-screen (EGL) from the world's own camera.
#   bash renders/make.sh            # both galleries (about 2.5 minutes on 2 cores)
#   bash renders/make.sh planar     # planar_tools only (about 20 s)
#   bash renders/make.sh arm3d      # arm3d_tools only (docs/arm3d.md; about 2 minutes)
#   bash renders/make.sh contact    # planar_tools_contact only (docs/contact.md; about 1 minute)
# The trial files go to a temporary folder; only the pictures are kept here.
set -euo pipefail
cd "$(dirname "$0")/.."
BIN=${BIN:-.venv/bin}
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT

# gallery WORLD ITERATIONS SEED PREFIX GIF_EVENT
gallery() {
    local trial="$TMP/$1_seed$3.npz"
    "$BIN/hacob-mj" trial --env "$1" --condition H-P-AMB --iterations "$2" --seed "$3" \
        --out "$trial" --no-progress
    for event in grasp ball box; do
        "$BIN/hacob-mj" render --trial "$trial" --event "first-$event" --out "renders/$4first_$event.png" --overwrite
    done
    "$BIN/hacob-mj" render --trial "$trial" --event "first-$5" --out "renders/$4first_$5.gif" --overwrite \
        --width 240 --height 240
}

which=${1:-all}
case "$which" in
    planar|all) gallery planar_tools 6000 3 "" box ;;&
    # seed 0's first ball in a box is iteration 24101
    arm3d|all) gallery arm3d_tools 24100 0 arm3d_ ball ;;&
    # pushed, not carried: seed 0 first moves the ball at iteration 6985, into a box at 7340
    contact|all) gallery planar_tools_contact 7300 0 contact_ box ;;
    planar|arm3d) ;;
    *) echo "usage: $0 [planar|arm3d|contact|all]" >&2; exit 2 ;;
esac
