#!/usr/bin/env bash
# The README's "Command line" block against the binary: every subcommand `archangel --help` lists is
# in the block, and each subcommand's long options there are exactly those of `archangel SUB --help`.
# Usage: readme_cli.sh SOURCE_DIR ARCHANGEL_BINARY
set -euo pipefail
src=$1
bin=$2
readme="$src/README.md"

# The fenced block after "## Command line"; a line indented by spaces continues the one above.
block=$(awk '/^## Command line/ {on = 1; next} on && /^```/ {if (in_block) exit; in_block = 1; next}
             in_block {print}' "$readme")
if [[ -z $block ]]; then
  echo "FAIL: $readme has no fenced block after '## Command line'" >&2
  exit 1
fi
joined=$(awk '/^archangel / {if (line != "") print line; line = $0; next} {line = line " " $0}
              END {if (line != "") print line}' <<<"$block")

options_of_help() {  # the long options `archangel $1 --help` lists, one per line, sorted
  "$bin" "$1" --help | grep -oE '^ +(-[a-zA-Z],)?--[a-z][a-z-]*' | grep -oE -- '--[a-z][a-z-]*' |
    grep -vx -- '--help' | sort -u
}
options_of_readme() {  # the long options of the README lines for subcommand $1 (-x for its --help's -x,--long)
  local shorts
  shorts=$("$bin" "$1" --help | sed -nE 's/^ +-([a-zA-Z]),--([a-z][a-z-]*).*/s| -\1 | --\2 |g/p')
  grep -E "^archangel $1( |$)" <<<"$joined" | sed -E 's/([[|]|$)/ \1/g' | sed -E "${shorts:-s/^//}" |
    grep -oE -- '--[a-z][a-z-]*' | grep -vx -- '--help' | sort -u || true
}

subcommands=$("$bin" --help | awk '/^Subcommands:/ {on = 1; next} on && /^  [a-z]/ {print $1} on && /^$/ {exit}')
if [[ -z $subcommands ]]; then
  echo "FAIL: '$bin --help' lists no subcommands" >&2
  exit 1
fi
failed=0
for sub in $subcommands; do
  if ! grep -qE "^archangel $sub( |$)" <<<"$joined"; then
    echo "FAIL: README.md's command line does not show 'archangel $sub'" >&2
    failed=1
    continue
  fi
  missing=$(comm -23 <(options_of_help "$sub") <(options_of_readme "$sub"))
  extra=$(comm -13 <(options_of_help "$sub") <(options_of_readme "$sub"))
  if [[ -n $missing ]]; then
    echo "FAIL: README.md's 'archangel $sub' lacks" $missing "(archangel $sub --help has them)" >&2
    failed=1
  fi
  if [[ -n $extra ]]; then
    echo "FAIL: README.md's 'archangel $sub' shows" $extra "(archangel $sub --help has no such option)" >&2
    failed=1
  fi
done
# And no line of the block names a subcommand the binary does not have.
for shown in $(awk '{print $2}' <<<"$joined" | sort -u); do
  [[ $shown == --* ]] && continue
  if ! grep -qx -- "$shown" <<<"$subcommands"; then
    echo "FAIL: README.md's command line shows 'archangel $shown', which '$bin --help' does not list" >&2
    failed=1
  fi
done
if [[ $failed -eq 0 ]]; then
  echo "README.md's command line matches the binary: $(wc -w <<<"$subcommands") subcommands"
fi
exit $failed
