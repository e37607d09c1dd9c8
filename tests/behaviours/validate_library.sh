#!/usr/bin/env bash
# The shipped DTD and XSD accept every library file, so editors and xmllint agree with
# `archangel check` on the library (tests/behaviours/library_test.cpp checks the other side), and the
# file that uses every element and attribute of the language (tests/behaviours/every_element.xml).
set -euo pipefail
src=$1
status=0
while IFS= read -r f; do
  xmllint --noout --dtdvalid "$src/behaviours/archangel.dtd" "$f" || { echo "DTD rejects $f"; status=1; }
  xmllint --noout --schema "$src/behaviours/archangel.xsd" "$f" 2>/dev/null || {
    xmllint --noout --schema "$src/behaviours/archangel.xsd" "$f" || true
    echo "XSD rejects $f"; status=1; }
done < <(find "$src/behaviours/library" -name '*.xml' | sort; echo "$src/tests/behaviours/every_element.xml")
exit $status
