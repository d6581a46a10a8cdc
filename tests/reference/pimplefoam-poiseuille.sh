#!/usr/bin/env bash
# Run OpenFOAM's pimpleFoam on the planarPoiseuille tutorial with the Stokes (Newtonian)
# laminar model to t = 2 (the tutorial's test mode) and keep U and p at t = 2 as golden data.
#   tests/reference/pimplefoam-poiseuille.sh [OUTDIR]
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(cd "$here/../.." && pwd)"
out="${1:-$here/golden/planarPoiseuille-pimpleFoam}"
source "$repo/scripts/openfoam-env.sh"
if [ "${OPENFOAM_AVAILABLE:-0}" != 1 ]; then
    echo "pimplefoam-poiseuille: OpenFOAM not installed" >&2
    exit 2
fi
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cp -r "$repo/foam-cases/planarPoiseuille" "$work/case"
cd "$work/case"
bash ./prepare.sh . 2 Stokes
blockMesh > log.blockMesh 2>&1
pimpleFoam > log.pimpleFoam 2>&1
mkdir -p "$out/2" "$out/polyMesh"
cp 2/U 2/p "$out/2/"
cp constant/polyMesh/* "$out/polyMesh/"
tail -n 30 log.pimpleFoam > "$out/log.pimpleFoam.tail"
echo "pimplefoam-poiseuille: wrote $out"
