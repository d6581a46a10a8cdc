#!/usr/bin/env bash
# V2 drum MD2 (SPEC §6, the seed's section 4; issues 5 and 6): the variants of
# foam-cases/drum-md2 run by granfoam to endTime (default 20 s of rotation), each reported
# at the end time by converters/drum_md2_report.py: the free-surface tilt (fitted), the
# active/passive boundary on axis 1, the free-surface velocity against U_max; with each
# run's alpha_p bounds, particle volume error and wall time; PNG figures and a Markdown
# report of all variants in WORK/report by converters/drum_report.py.
#
#   scripts/drum-md2.sh [--end T] [--work DIR] [--variants "slidingWall rotorStator"]
#                       [--div-u SCHEME]
#
# --div-u SCHEME  the momentum equations' convection, the divSchemes entries
#               div(alphaRhoPhi.*,U.*) (upwind as shipped; e.g. "limitedLinearV 1", which the
#               two-fluid solver runs deferred)
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
end=20; work=/tmp/granfoam-drum-md2; variants="slidingWall rotorStator"; divu=""
while [ $# -gt 0 ]; do
  case "$1" in
    --end) end="$2"; shift 2 ;;
    --work) work="$2"; shift 2 ;;
    --variants) variants="$2"; shift 2 ;;
    --div-u) divu="$2"; shift 2 ;;
    *) echo "unknown option $1" >&2; exit 2 ;;
  esac
done
gf="${GRANFOAM:-$root/target/release/granfoam}"  # GRANFOAM=path runs another build
[ -x "$gf" ] || (cd "$root" && cargo build --release)
py="$root/converters/.venv/bin/python"; [ -x "$py" ] || py=python3
mkdir -p "$work"
for v in $variants; do
  d="$work/$v"
  "$root/foam-cases/drum-md2/prepare.sh" "$d" "$v" "$end" > /dev/null
  if [ -n "$divu" ]; then
    sed -i -E "s/^(\s*\"div\\\\\(alphaRhoPhi\.\*,U\.\*\\\\\)\"\s+Gauss )[^;]+;/\1$divu;/" "$d/system/fvSchemes"
    grep -qE "alphaRhoPhi.*U.*Gauss $divu;" "$d/system/fvSchemes" \
      || { echo "drum-md2: div(alphaRhoPhi.*,U.*) not set" >&2; exit 2; }
  fi
  t0=$(date +%s.%N)
  (cd "$d" && "$gf" run -case . > log.granfoam 2>&1)
  t1=$(date +%s.%N)
  echo "$v: $end s physical in $(echo "$t1 - $t0" | bc) s wall"
  grep 'alpha.particles min' "$d/log.granfoam" | tail -1
  last=$(ls "$d" | grep -E '^[0-9.e+-]+$' | sort -g | tail -1)
  "$py" "$root/converters/drum_md2_report.py" "$d" --time "$last" --granfoam "$gf"
done
"$py" "$root/converters/drum_report.py" --md2 "$work" --md2-variants "$variants" --granfoam "$gf" --out "$work/report"
