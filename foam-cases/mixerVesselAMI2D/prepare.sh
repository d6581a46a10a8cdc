#!/usr/bin/env bash
# OpenFOAM 1912's pimpleFoam laminar/mixerVesselAMI2D tutorial, meshed as its makeMesh does:
#   m4 system/blockMeshDict.m4 > system/blockMeshDict; blockMesh; topoSet
# (OpenFOAM's blockMesh and topoSet; m4 and perl for the macro file). The tutorial's Allrun
# then runs pimpleFoam in parallel; granfoam's comparison uses a serial pimpleFoam run.
# Usage: prepare.sh CASE_DIR [endTime]   (endTime: rewrite system/controlDict's endTime
# for a shortened run, so give it a copy of the case; default: the tutorial's 5)
set -euo pipefail
case="$(cd "${1:?case dir}" && pwd)"
end="${2:-}"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
# the repository's OpenFOAM environment when run from the checkout, else Debian's layout
if [ -r "$here/../../scripts/openfoam-env.sh" ]; then
    # shellcheck disable=SC1091
    source "$here/../../scripts/openfoam-env.sh"
else
    export WM_PROJECT_DIR="${WM_PROJECT_DIR:-/usr/share/openfoam}"
    command -v blockMesh >/dev/null 2>&1 && OPENFOAM_AVAILABLE=1
fi
if [ "${OPENFOAM_AVAILABLE:-0}" != 1 ]; then
    echo "mixerVesselAMI2D/prepare.sh: OpenFOAM (blockMesh, topoSet) not installed" >&2
    exit 2
fi
cd "$case"
m4 system/blockMeshDict.m4 > system/blockMeshDict
blockMesh > log.blockMesh 2>&1 || { tail -n 20 log.blockMesh >&2; exit 1; }
topoSet > log.topoSet 2>&1 || { tail -n 20 log.topoSet >&2; exit 1; }
if [ -n "$end" ]; then
    sed -i -E "s/^(endTime[[:space:]]+)[^;]*;/\1$end;/" system/controlDict
fi
