#!/bin/bash
# The JSON Schema of the study file (assets/study.schema.json) against the studies koopinv
# ships and documents, with a real validator: Debian's python3-jsonschema (make test installs
# it). See study_schema_test.py for what is checked.
#
#   study_schema_test.sh KOOPINV_BINARY SOURCE_DIR
#
# Exit codes: 0 passed, 1 failed, 77 skipped (no python3 with the jsonschema module).
# SPDX-License-Identifier: GPL-3.0-or-later
set -uo pipefail

if [ "$#" -ne 2 ]; then
  echo "usage: study_schema_test.sh KOOPINV_BINARY SOURCE_DIR" >&2
  exit 2
fi
here=$(dirname "$(realpath "$0")")

# Debian's own python3, whose jsonschema the package installs, whatever python3 comes first on
# PATH; another python3 only where there is none.
python=/usr/bin/python3
[ -x "$python" ] || python=$(command -v python3) || {
  echo "SKIP: no python3 (install python3-jsonschema; make test does, as root)"
  exit 77
}
"$python" -c 'import jsonschema' 2>/dev/null || {
  echo "SKIP: $python has no jsonschema module (install python3-jsonschema; make test does, as root)"
  exit 77
}
exec "$python" "$here/study_schema_test.py" "$1" "$2"
