#!/usr/bin/env bash
# docs/deployment.md section 1 as a user types it: its commands that fill /etc/archangel, run
# twice (they are meant to be re-run) into a scratch directory instead, give configurations that
# `archangel check --config --werror` accepts; and a file edited there stays as it is.
#
#   tests/tools/deployment_install.sh SOURCE_DIR ARCHANGEL
set -euo pipefail
src=$1
archangel=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
etc="$work/etc/archangel"

# The install block's lines that write /etc/archangel (not the build, the binary or iceoryx's file).
sed -n '/^## 1\. Install/,/^## 2\./p' "$src/docs/deployment.md" |
  awk '/^```/ { inside = !inside; next } inside' |
  grep -E '^(mkdir|cp|find) .*/etc/archangel' >"$work/install.sh" || true
[ -s "$work/install.sh" ] || { echo "docs/deployment.md: no install commands for /etc/archangel found" >&2; exit 1; }
sed -i "s#/etc/archangel#$etc#g" "$work/install.sh"
echo "install commands from docs/deployment.md:"
sed 's/^/  /' "$work/install.sh"

(cd "$src" && bash "$work/install.sh")  # as typed: a cp -n that skips may exit 1 (coreutils 9.2+)
echo '<!-- edited on the control PC -->' >>"$etc/control-pc.xml"
(cd "$src" && bash "$work/install.sh")  # as typed: a cp -n that skips may exit 1 (coreutils 9.2+)
grep -q 'edited on the control PC' "$etc/control-pc.xml" || { echo "a second install overwrote an edited file" >&2; exit 1; }

status=0
for c in control-pc control-pc-lego control-pc-sim; do
  if ! "$archangel" check --config "$etc/$c.xml" --werror; then
    echo "$etc/$c.xml, installed as docs/deployment.md says, does not pass check --config" >&2
    status=1
  fi
done
exit $status
