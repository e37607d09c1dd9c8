#!/usr/bin/env bash
# The main job on its embedded default. Until the simulator lands this is what a behaviour author
# does first: check the shipped behaviour library, flatten it into a table file and show its
# statistics. Run through `tools/setup.sh demo`, which builds first.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$here"
archangel=build/release/archangel
[ -x "$archangel" ] || { echo "demo: $archangel is missing; run tools/setup.sh demo" >&2; exit 1; }
echo "== archangel check --werror --stats behaviours/library"
"$archangel" check --werror --stats behaviours/library
echo
echo "== archangel flatten behaviours/library -o build/release/library.atbl"
"$archangel" flatten behaviours/library -o build/release/library.atbl
echo "wrote build/release/library.atbl ($(stat -c %s build/release/library.atbl) bytes)"
echo
echo "== archangel flatten --dump text build/release/library.atbl (first lines)"
"$archangel" flatten --dump text build/release/library.atbl | head -n 24
