#!/usr/bin/env bash
# The main job on its embedded default: the shipped behaviour library, checked, then run closed
# loop in the field simulator on each of the thesis's challenges (lockstep: perception, engine,
# motion and command sequencing exactly as on the control PC, the field simulated at 1 kHz with a
# 30 Hz camera). Prints each challenge's score. Run through `tools/setup.sh demo`, which builds
# first.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$here"
archangel=build/release/archangel
[ -x "$archangel" ] || { echo "demo: $archangel is missing; run tools/setup.sh demo" >&2; exit 1; }
echo "== archangel check --werror behaviours/library"
"$archangel" check --werror behaviours/library && echo "behaviour library: no errors, no warnings"
echo
echo "== archangel sim --challenge NAME   (each thesis challenge, its shipped behaviours, seed 1)"
for challenge in racetrack treasure_hunt treasure_hunt_tank obstacle_run goal_scoring goal_scoring_keeper passing; do
  "$archangel" sim --challenge "$challenge"
done
echo
echo "Next: $archangel sim --challenge goal_scoring --seed 7 --trace /tmp/trace.csv  (one CSV line per cycle)"
