#!/usr/bin/env bash
# The main job on its embedded default: the control-PC daemon (`archangel run`, no --config) with
# the field simulator as the world and an iceoryx RouDi in the process. World frames reach the
# SCHED_FIFO control thread through shared memory exactly as a camera's would; commands go out
# through the sender thread; `archangel status` reads the statistics from shared memory meanwhile,
# and every control cycle is recorded, then replayed and checked command for command.
# Before it, the shipped behaviour library and the daemon's configuration are checked; after it,
# every thesis challenge runs lockstep (as fast as the CPU allows, deterministic) and prints its
# score. Run through `tools/setup.sh demo`, which builds first.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$here"
archangel=build/release/archangel
[ -x "$archangel" ] || { echo "demo: $archangel is missing; run tools/setup.sh demo" >&2; exit 1; }
echo "== archangel check --werror behaviours/library"
"$archangel" check --werror behaviours/library && echo "behaviour library: no errors, no warnings"
echo "== archangel check --werror --config config/control-pc-sim.xml   (what the daemon below will load)"
"$archangel" check --werror --config config/control-pc-sim.xml && echo "configuration: the daemon can start it"
echo
recording=build/demo-run.rec
echo "== archangel run --seconds 20 --record $recording   (embedded default: config/control-pc-sim.xml, goal scoring)"
"$archangel" run --seconds 20 --record "$recording" 2> >(grep --line-buffered -v -e '^Log level' -e '^Reserving' -e 'Reserving shared memory' -e '^RouDi is ready' >&2) &
daemon=$!
sleep 10
echo
echo "== archangel status   (while it runs, read from shared memory)"
"$archangel" status 2> >(grep --line-buffered -v '^Log level' >&2) || true
echo
wait "$daemon"
echo
echo "== archangel replay $recording   (every cycle the daemon ran, replayed and checked bit for bit)"
"$archangel" replay "$recording" 2> >(grep --line-buffered -v '^Log level' >&2)
echo
echo "== archangel sim --challenge NAME   (each thesis challenge lockstep, its shipped behaviours, seed 1)"
for challenge in racetrack treasure_hunt treasure_hunt_tank obstacle_run goal_scoring goal_scoring_keeper goal_scoring_ssl passing; do
  "$archangel" sim --challenge "$challenge"
done
echo
echo "Next: $archangel run --config config/control-pc.xml   (grSim: vision on 10020, commands to 20011)"
echo "      $archangel sim --challenge goal_scoring --seed 7 --trace /tmp/trace.csv  (one CSV line per cycle)"
echo "      $archangel sim --challenge goal_scoring --svg /tmp/run.svg   (the run drawn: paths coloured by behaviour)"
echo "      $archangel sim --challenge treasure_hunt --seeds 20   (twenty seeds judged against the challenge's acceptance)"
echo "      $archangel sim --challenge passing --record /tmp/passing.rec   (a recording for a CI replay test; it prints the replay command)"
echo "      $archangel record --out /tmp/scene.rec --seconds 5   (beside that daemon: the recording names its configuration), then $archangel replay /tmp/scene.rec"
echo "      $archangel replay /tmp/scene.rec --against DIR   (where a changed behaviour set first decides otherwise, and why)"
echo "      $archangel replay /tmp/scene.rec --svg /tmp/scene.svg   (the recorded scene drawn as these behaviours decide on it)"
echo "      docs/authoring.md   (changing a behaviour set, step by step)"
