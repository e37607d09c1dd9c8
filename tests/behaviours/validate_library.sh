#!/usr/bin/env bash
# The shipped DTD and XSD accept every library file, so editors and xmllint agree with
# `archangel check` on the library (tests/behaviours/library_test.cpp checks the other side), and the
# file that uses every element and attribute of the language (tests/behaviours/good/every_element.xml).
set -euo pipefail
src=$1
status=0
while IFS= read -r f; do
  xmllint --noout --dtdvalid "$src/behaviours/archangel.dtd" "$f" || { echo "DTD rejects $f"; status=1; }
  xmllint --noout --schema "$src/behaviours/archangel.xsd" "$f" 2>/dev/null || {
    xmllint --noout --schema "$src/behaviours/archangel.xsd" "$f" || true
    echo "XSD rejects $f"; status=1; }
done < <(find "$src/behaviours/library" -name '*.xml' | sort; echo "$src/tests/behaviours/good/every_element.xml")

# The other direction, element by element: an attribute neither names is refused by both (as the
# parser refuses it: tests/behaviours/language_test.cpp), and facingGoal is checkFacingGoal's twin.
every="$src/tests/behaviours/good/every_element.xml"
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
sed 's/checkFacingGoal=/facingGoal=/' "$every" >"$scratch/facing.xml"
xmllint --noout --dtdvalid "$src/behaviours/archangel.dtd" "$scratch/facing.xml" || { echo "DTD rejects facingGoal"; status=1; }
xmllint --noout --schema "$src/behaviours/archangel.xsd" "$scratch/facing.xml" 2>/dev/null || {
  echo "XSD rejects facingGoal"; status=1; }
elements=$(perl -0777 -pe 's/<!--.*?-->//gs' "$every" | grep -oE '<[a-z_]+' | tr -d '<' | sort -u)
for e in $elements; do
  # The first <e ...> (or <e>, <e/>) of the file gets an attribute no grammar has.
  perl -0777 -pe "s/<$e(?=[\s>\/])/<$e zz_unknown=\"1\"/" "$every" >"$scratch/bad.xml"
  cmp -s "$every" "$scratch/bad.xml" && { echo "every_element.xml has no <$e>"; status=1; continue; }
  if xmllint --noout --dtdvalid "$src/behaviours/archangel.dtd" "$scratch/bad.xml" 2>/dev/null; then
    echo "DTD takes an unknown attribute on <$e>"; status=1
  fi
  if xmllint --noout --schema "$src/behaviours/archangel.xsd" "$scratch/bad.xml" 2>/dev/null; then
    echo "XSD takes an unknown attribute on <$e>"; status=1
  fi
done
[[ $(wc -w <<<"$elements") -ge 35 ]] || { echo "every_element.xml has only $(wc -w <<<"$elements") elements"; status=1; }
exit $status
