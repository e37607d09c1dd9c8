#!/usr/bin/env bash
# Every diagnostic code the sources report (the second argument of a diagnostics call: error, warning,
# note, report, abort) is listed in the "Diagnostics" section of the reference that covers it, and
# every code listed there is one the sources report:
#   the XML reader and the behaviour language -> docs/behaviour-language.md
#   the configuration and the command line    -> docs/configuration.md (or the behaviour one)
# Usage: diagnostic_codes.sh SOURCE_DIR
set -euo pipefail
src=$1

codes_in_sources() {  # the codes the given files report, one per line, sorted
  perl -0777 -ne 'while (/\b(?:error|warning|note|report|abort)\(\s*[^;"]*?,\s*"([a-z][a-z0-9]*(?:-[a-z0-9]+)+|[a-z]+)"/g) {
                    print "$1\n" }' "$@" | sort -u
}
codes_in_doc() {  # the `codes` of a document's "## Diagnostics" section (tables: their first column)
  awk -v tables="$2" '/^## Diagnostics/ {on = 1; next} on && /^## / {exit}
                      on && tables == "" {print} on && tables != "" && /^\| `/ {split($0, cell, "|"); print cell[2]}' "$1" |
    grep -oE '`[a-z][a-z0-9-]*`' | tr -d '`' | sort -u
}

language_doc=$(codes_in_doc "$src/docs/behaviour-language.md" "")
config_doc=$(codes_in_doc "$src/docs/configuration.md" tables)
language_src=$(codes_in_sources "$src"/behaviours/src/*.cpp "$src"/config/src/xml.cpp)
config_src=$(codes_in_sources "$src"/config/src/system.cpp "$src"/tools/archangel/*.cpp \
  $(find "$src/drivers/src" -name '*.cpp'))
if [[ -z $language_doc || -z $config_doc || -z $language_src || -z $config_src ]]; then
  echo "FAIL: found no codes (a Diagnostics section or the sources moved)" >&2
  exit 1
fi

failed=0
say() { echo "FAIL: $*" >&2; failed=1; }
for c in $(comm -23 <(echo "$language_src") <(echo "$language_doc")); do
  say "code '$c' (behaviours/, config/src/xml.cpp) is not in docs/behaviour-language.md's Diagnostics"
done
for c in $(comm -23 <(echo "$config_src") <(sort -u <<<"$config_doc"$'\n'"$language_doc")); do
  say "code '$c' (configuration, command line) is not in docs/configuration.md's Diagnostics"
done
for c in $(comm -13 <(echo "$language_src") <(echo "$language_doc")); do
  say "docs/behaviour-language.md lists code '$c', which no behaviour or XML source reports"
done
for c in $(comm -13 <(sort -u <<<"$config_src"$'\n'"$language_src") <(echo "$config_doc")); do
  say "docs/configuration.md lists code '$c', which no source reports"
done
if [[ $failed -eq 0 ]]; then
  echo "every diagnostic code is documented: $(wc -l <<<"$language_src") of the language, $(wc -l <<<"$config_src") of" \
    "the configuration and command line"
fi
exit $failed
