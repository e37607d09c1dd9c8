#!/usr/bin/env bash
# docs/deployment.md section 1 as a user types it, into a scratch directory instead of / : its
# `cmake --install` and the commands that fill /etc/archangel, run twice (they are meant to be
# re-run). Then the installed binary, away from the source tree, finds its own challenges and
# embedded default; the installed units name it; the configurations copied to /etc/archangel pass
# `archangel check --config --werror` and the challenges there run, as they are; and a file edited
# there stays as it is.
#
#   tests/tools/deployment_install.sh SOURCE_DIR BUILD_DIR CMAKE
set -euo pipefail
src=$1
build=$2
cmake=$3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
prefix="$work/usr/local"
etc="$work/etc/archangel"
fail() { echo "$*" >&2; exit 1; }

# The install block's lines that install the build and write /etc (not the clone, the build or --version).
sed -n '/^## 1\. Install/,/^## 2\./p' "$src/docs/deployment.md" |
  awk '/^```/ { inside = !inside; next } inside' |
  grep -E '^(cmake --install|install|mkdir|cp) ' >"$work/install.sh" || true
grep -q '^cmake --install build/release' "$work/install.sh" ||
  fail "docs/deployment.md: no 'cmake --install build/release' in its install commands"
grep -q '/etc/archangel' "$work/install.sh" || fail "docs/deployment.md: no install commands for /etc/archangel found"
sed -i -e "s#^cmake --install build/release#\"$cmake\" --install \"$build\" --prefix /usr/local#" \
  -e "s#/usr/local#$prefix#g" -e "s#/etc/#$work/etc/#g" "$work/install.sh"
echo "install commands from docs/deployment.md:"
sed 's/^/  /' "$work/install.sh"

(cd "$src" && bash "$work/install.sh" >/dev/null)  # a cp -n that skips may exit 1 (coreutils 9.2+): as typed
[ -f "$etc/config/control-pc.xml" ] || fail "no $etc/config/control-pc.xml after the install commands"
echo '<!-- edited on the control PC -->' >>"$etc/config/control-pc.xml"
(cd "$src" && bash "$work/install.sh" >/dev/null)
grep -q 'edited on the control PC' "$etc/config/control-pc.xml" || fail "a second install overwrote an edited file"
[ -f "$work/etc/iceoryx/roudi_config.toml" ] || fail "RouDi's configuration was not installed"

archangel="$prefix/bin/archangel"
[ -x "$archangel" ] || fail "cmake --install put no binary in $prefix/bin"
"$archangel" --version

# Away from the source tree and the build: its challenges and its embedded default are the installed ones.
cd "$work"
out=$("$archangel" sim --challenge racetrack --seconds 2 --json 2>/dev/null) || fail "the installed binary's sim failed"
grep -q "\"challenge_file\": \"$prefix/share/archangel/config/challenges/racetrack.xml\"" <<<"$out" ||
  fail "the installed binary did not run its installed challenge: $out"
"$archangel" check --config "$prefix/share/archangel/config/control-pc-sim.xml" --werror ||
  fail "the installed embedded default does not pass check --config"

for unit in archangel archangel-vision iox-roudi; do
  [ -f "$prefix/share/archangel/systemd/$unit.service" ] || fail "no installed $unit.service"
done
# The daemon and the vision process run the site configuration, with the installed binary.
for unit in archangel:run archangel-vision:vision; do
  file="$prefix/share/archangel/systemd/${unit%%:*}.service"
  grep -q "^ExecStart=$archangel ${unit##*:} --config /etc/archangel/config/control-pc.xml\$" "$file" ||
    fail "the installed ${unit%%:*}.service does not start $archangel ${unit##*:}
$(grep ExecStart "$file")"
done

# The units as systemd reads them (every key known, the binaries there), where systemd is installed.
if command -v systemd-analyze >/dev/null; then
  # An unknown key is only a warning to it (exit 0): any word it says is a fault here.
  said=$(cd "$prefix/share/archangel/systemd" && systemd-analyze verify ./archangel.service ./archangel-vision.service ./iox-roudi.service 2>&1) ||
    fail "systemd-analyze verify refuses the installed units: $said"
  [ -z "$said" ] || fail "systemd-analyze verify finds fault with the installed units: $said"
else
  echo "systemd-analyze is not installed here: the units' syntax is not checked"
fi

status=0
for c in control-pc control-pc-lego control-pc-sim; do
  if ! "$archangel" check --config "$etc/config/$c.xml" --werror; then
    echo "$etc/config/$c.xml, installed as docs/deployment.md says, does not pass check --config" >&2
    status=1
  fi
done
# The site configuration edited for the vision service (docs/deployment.md, section 4): the daemon on
# the vision process's frames.
sed 's/<vision source="udp"/<vision source="shm"/' "$etc/config/control-pc.xml" > "$etc/config/control-pc-shm.xml"
grep -q '<vision source="shm"' "$etc/config/control-pc-shm.xml" || { echo "control-pc.xml has no <vision source=\"udp\"" >&2; status=1; }
if ! "$archangel" check --config "$etc/config/control-pc-shm.xml" --werror; then
  echo "control-pc.xml with <vision source=\"shm\"> (for archangel-vision.service) does not pass check --config" >&2
  status=1
fi
# The copied challenges find their behaviours through the copies' relative paths.
for c in "$etc"/config/challenges/*.xml; do
  "$archangel" sim --challenge "$c" --seconds 1 >/dev/null || { echo "$c, copied as docs/deployment.md says, does not run" >&2; status=1; }
done
exit $status
