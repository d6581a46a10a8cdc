#!/usr/bin/env bash
# Run OpenFOAM's icoFoam on the unmodified cavity tutorial (foam-cases/cavity, a copy of
# OpenFOAM 1912's incompressible/icoFoam/cavity/cavity) and keep U and p at t = 0.5 as golden
# data (tests/reference/golden/cavity-icoFoam/0.5/{U,p}).
#   tests/reference/icofoam-cavity.sh [OUTDIR]    (default: the golden folder)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(cd "$here/../.." && pwd)"
out="${1:-$here/golden/cavity-icoFoam}"
source "$repo/scripts/openfoam-env.sh"
if [ "${OPENFOAM_AVAILABLE:-0}" != 1 ]; then
    echo "icofoam-cavity: OpenFOAM not installed" >&2
    exit 2
fi
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cp -r "$repo/foam-cases/cavity" "$work/cavity"
cd "$work/cavity"
blockMesh > log.blockMesh 2>&1
icoFoam > log.icoFoam 2>&1
mkdir -p "$out/0.5"
cp 0.5/U 0.5/p "$out/0.5/"
cp log.icoFoam "$out/log.icoFoam"
echo "icofoam-cavity: wrote $out"
