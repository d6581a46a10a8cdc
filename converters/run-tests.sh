#!/usr/bin/env bash
# Run the converter tests: creates converters/.venv if needed, then pytest.
# Extra arguments go to pytest (e.g. converters/run-tests.sh -k tet -x).
# Exit status is pytest's, except that "no tests collected" (pytest's 5) is a failure (1).
# The end-to-end tests use the granfoam binary ($GRANFOAM, else target/{release,debug}/granfoam,
# else PATH) and OpenFOAM's checkMesh; they are skipped (with the reason) when either is missing.
set -uo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
"$here/setup-venv.sh" || { echo "run-tests: setting up the venv failed" >&2; exit 1; }
cd "$here"
"$here/.venv/bin/python" -m pytest -p no:cacheprovider -ra "$here/tests" "$@"
rc=$?
if [[ $rc -eq 5 ]]; then
    echo "run-tests: error: pytest collected no tests" >&2
    exit 1
fi
exit $rc
