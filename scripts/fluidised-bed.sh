#!/usr/bin/env bash
# twoPhaseEulerFoam's fluidisedBed tutorial (OpenFOAM 1912; laminar, or RAS with --tutorial RAS), run unmodified by
# granfoam and by twoPhaseEulerFoam, then compared: time-averaged pressure drop and bed
# height (converters/fluidised_bed_compare.py). Issue 5 / SPEC V3.
#
#   scripts/fluidised-bed.sh [--end T] [--work DIR] [--golden] [--skip-openfoam]
#                            [--against-golden] [--tutorial laminar|RAS]
#
# --end T      endTime of both runs (default: the tutorial's 2 s)
# --golden     write the twoPhaseEulerFoam figures to tests/reference/golden/fluidised-bed/
#              (fluidised-bed-ras/ for the RAS tutorial)
# --skip-openfoam  reuse DIR/openfoam from an earlier run
# --against-golden run granfoam only and compare it with the committed twoPhaseEulerFoam
#              figures (tests/reference/golden/fluidised-bed[-ras]/, the tutorial's 2 s); no
#              timing ratio then, as there is no twoPhaseEulerFoam run in the same invocation
# Prints both codes' wall and CPU times and their ratio.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
end=2; work=/tmp/granfoam-fluidised-bed; golden=0; skip_of=0; kind=laminar
while [ $# -gt 0 ]; do
  case "$1" in
    --end) end="$2"; shift 2 ;;
    --work) work="$2"; shift 2 ;;
    --golden) golden=1; shift ;;
    --skip-openfoam) skip_of=1; shift ;;
    --against-golden) skip_of=2; shift ;;
    --tutorial) kind="$2"; shift 2 ;;
    *) echo "unknown option $1" >&2; exit 2 ;;
  esac
done
case "$kind" in laminar|RAS) ;; *) echo "--tutorial: laminar or RAS, not $kind" >&2; exit 2 ;; esac
tut=/usr/share/doc/openfoam-examples/examples/multiphase/twoPhaseEulerFoam/$kind/fluidisedBed
[ -d "$tut" ] || { echo "OpenFOAM tutorials missing: run scripts/install-openfoam.sh" >&2; exit 1; }
source "$root/scripts/openfoam-env.sh"
gf="${GRANFOAM:-$root/target/release/granfoam}"  # GRANFOAM=path runs another build
[ -x "$gf" ] || (cd "$root" && cargo build --release)
mkdir -p "$work"
prep() {
  rm -rf "$1"; cp -r "$tut" "$1"
  (cd "$1" && blockMesh > log.blockMesh 2>&1)
  sed -i "s/^endTime .*/endTime         $end;/" "$1/system/controlDict"
}
timed() { # dir label command...
  local d="$1" l="$2"; shift 2
  local t0 t1; t0=$(date +%s.%N)
  ( cd "$d" && /usr/bin/time -f "%U %S" -o time.cpu "$@" > "log.$l" 2>&1 )
  t1=$(date +%s.%N)
  echo "$(echo "$t1 - $t0" | bc) $(awk '{print $1+$2}' "$d/time.cpu")" > "$d/time.txt"
}
gdir="$root/tests/reference/golden/fluidised-bed"; [ "$kind" = RAS ] && gdir="$gdir-ras"
[ "$skip_of" = 2 ] && [ "$golden" = 1 ] && { echo "--golden needs a twoPhaseEulerFoam run, not --against-golden" >&2; exit 2; }
if [ "$skip_of" = 0 ]; then
  prep "$work/openfoam"
  echo "twoPhaseEulerFoam to t = $end ..."
  timed "$work/openfoam" twoPhaseEulerFoam twoPhaseEulerFoam
fi
prep "$work/granfoam"
echo "granfoam to t = $end ..."
timed "$work/granfoam" granfoam "$gf" run -case .
read -r wgf cgf < "$work/granfoam/time.txt"
py="$root/converters/.venv/bin/python"; [ -x "$py" ] || py=python3
if [ "$skip_of" = 2 ]; then
  echo "wall: granfoam $wgf s; cpu: granfoam $cgf s (compared with the committed twoPhaseEulerFoam figures)"
  exec "$py" "$root/converters/fluidised_bed_compare.py" "$work/granfoam" "$gdir" --from "$(echo "$end / 2" | bc -l)"
fi
read -r wof cof < "$work/openfoam/time.txt"
echo "wall: granfoam $wgf s, twoPhaseEulerFoam $wof s, ratio twoPhaseEulerFoam/granfoam $(echo "scale=3; $wof / $wgf" | bc)"
echo "cpu:  granfoam $cgf s, twoPhaseEulerFoam $cof s, ratio twoPhaseEulerFoam/granfoam $(echo "scale=3; $cof / $cgf" | bc)"
args=("$work/granfoam" "$work/openfoam" --from "$(echo "$end / 2" | bc -l)")
[ "$golden" = 1 ] && args+=(--golden "$gdir")
"$py" "$root/converters/fluidised_bed_compare.py" "${args[@]}"
