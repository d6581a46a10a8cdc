#!/usr/bin/env bash
# Run OpenFOAM's pimpleFoam serially on the mixerVesselAMI2D tutorial (foam-cases/
# mixerVesselAMI2D, meshed by its prepare.sh as the tutorial's makeMesh does) to END and
# sample U along the radial line of tests/mixer_pimplefoam.rs with OpenFOAM's `sets`
# function object: type midPoint (one point in the middle of each cell the line crosses,
# so every point lies well inside one cell), interpolationScheme cell (that cell's value),
# on the mesh as it stands at END (the rotor turned by omega END, END/polyMesh/points).
#   tests/reference/pimplefoam-mixer.sh END [OUTDIR]
# END: 5 (the tutorial's endTime) or a shortened run (0.5 for CI). OUTDIR (default
# tests/reference/golden/mixerVesselAMI2D-pimpleFoam) gets U_radial_t<END>.csv,
# log.pimpleFoam.t<END>.tail and, with END = 5 or when missing, polyMesh/ (gzipped, what
# granfoam's test runs on where OpenFOAM is absent). GRANFOAM_KEEP_CASE=DIR keeps the run.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(cd "$here/../.." && pwd)"
end="${1:?END time (5 or a shortened run, e.g. 0.5)}"
out="${2:-$here/golden/mixerVesselAMI2D-pimpleFoam}"
source "$repo/scripts/openfoam-env.sh"
if [ "${OPENFOAM_AVAILABLE:-0}" != 1 ]; then
    echo "pimplefoam-mixer: OpenFOAM not installed" >&2
    exit 2
fi
mkdir -p "$out"
out="$(cd "$out" && pwd)"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cp -r "$repo/foam-cases/mixerVesselAMI2D" "$work/case"
cd "$work/case"
bash ./prepare.sh . "$end"
SECONDS=0
pimpleFoam > log.pimpleFoam 2>&1 || { tail -n 30 log.pimpleFoam >&2; exit 1; }
echo "pimplefoam-mixer: pimpleFoam to t = $end took ${SECONDS} s (serial)"
tn="$(foamListTimes -latestTime 2>/dev/null | tail -n 1)"
[ -n "$tn" ] || { echo "pimplefoam-mixer: no time directory written" >&2; exit 1; }
# the line: angle 20 degrees (between the blade at 0 and the baffle at 45, inside a column
# of cells: the mesh's radial lines are 3.75 degrees apart), mid-plane z = 0.005, points at
# r = 0.02 + 0.0025 (k + 1/2), k = 0..31
points="$(awk 'BEGIN { a = 20 * atan2(0, -1) / 180;
    for (k = 0; k < 32; k++) { r = 0.02 + 0.0025 * (k + 0.5);
        printf "(%.10f %.10f 0.005) ", r * cos(a), r * sin(a) } }')"
cat > system/sampleRadial <<DICT
FoamFile { version 2.0; format ascii; class dictionary; object sampleRadial; }
functions
{
    radial
    {
        type            sets;
        libs            ("libsampling.so");
        interpolationScheme cell;
        setFormat       csv;
        writeControl    writeTime;
        fields          (U);
        sets
        (
            radial { type cloud; axis xyz; points ($points); }
        );
    }
}
DICT
postProcess -dict system/sampleRadial -fields '(U)' -time "$tn" > log.postProcess 2>&1 \
    || { tail -n 30 log.postProcess >&2; exit 1; }
csv="$(find postProcessing -name 'radial*U*.csv' | head -n 1)"
[ -n "$csv" ] || { echo "pimplefoam-mixer: no sample written" >&2; tail -n 30 log.postProcess >&2; exit 1; }
cp "$csv" "$out/U_radial_t$end.csv"
tail -n 30 log.pimpleFoam > "$out/log.pimpleFoam.t$end.tail"
if [ "$end" = 5 ] || [ ! -d "$out/polyMesh" ]; then
    mkdir -p "$out/polyMesh"
    for f in boundary cellZones faces neighbour owner points; do
        gzip -9 -n -c "constant/polyMesh/$f" > "$out/polyMesh/$f.gz"
    done
fi
if [ -n "${GRANFOAM_KEEP_CASE:-}" ]; then
    rm -rf "$GRANFOAM_KEEP_CASE"
    cp -r "$work/case" "$GRANFOAM_KEEP_CASE"
fi
echo "pimplefoam-mixer: wrote $out/U_radial_t$end.csv"
