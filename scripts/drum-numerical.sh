#!/usr/bin/env bash
# V1 numerical drum (SPEC §6, the seed's section 3; issues 5 and 6): the variants of
# foam-cases/drum-numerical run by granfoam to endTime, then alpha_p and the particles'
# tangential velocity along the x axis at t = 30 s (121 points, centre to wall) compared
# between the methods (relative L2), with each run's wall time and its ratio to the seed's
# table 3 (730 s rotor/stator, 590 s sliding wall, 40 s on two cores) and the ratio of the
# rotor/stator's wall time to the sliding wall's (when both are in WORK); PNG figures and a
# Markdown report in WORK/report by converters/drum_report.py.
#
# The two methods are compared twice. On the same mesh (rotorStator against staticRotor: the
# sliding wall on the rotor/stator's mesh, the crown held static and the wall turning by
# rotatingWallVelocity; the seed ran both methods on its one 5120-cell mesh, SPEC §5 "one
# keyword apart for the same drum"): the methods' own difference and the cost of the motion.
# And each on its own mesh (rotorStator against slidingWall, the conformal mesh whose crown has
# 128 x 10 cells against 160 x 8): the methods' difference plus the two meshes'.
#
#   scripts/drum-numerical.sh [--end T] [--sample-time T] [--work DIR]
#                             [--variants "slidingWall rotorStator staticRotor mrf"]
#                             [--max-dt DT] [--outer N] [--p-smoother S] [--alpha-subcycles N]
#                             [--ddt-u SCHEME] [--div-u SCHEME] [--threads N]
#                             [--side-by-side] [--rounds N]
#                             [--compare-with DIR]
#                             [--fluctuation-coeff C] [--refine N]
#                             [--u-tolerance TOL] [--p-tolerance TOL]
#
# --outer N     fvSolution's nOuterCorrectors (the case ships 1)
# --u-tolerance TOL  the momentum solvers' tolerance, fvSolution's "U.*" entry (the case
#               ships 1e-8; OpenFOAM's twoPhaseEulerFoam tutorials take 1e-5)
# --p-tolerance TOL  p_rgh's tolerance (the case ships 1e-7; p_rghFinal takes it over)
# --p-smoother S  the smoother of p_rgh's GAMG (the case ships GaussSeidel; DIC before)
# --alpha-subcycles N  fvSolution's nAlphaSubCycles (the α equation in N sub-steps a step)
# --div-u SCHEME  the momentum equations' convection, the divSchemes entries
#               div(alphaRhoPhi.*,U.*) (upwind as shipped; e.g. "limitedLinearV 1", which the
#               two-fluid solver runs deferred)
# --ddt-u SCHEME  the momentum equations' time scheme, the ddtSchemes entries
#               ddt(alpha.<phase>,thermo:rho.<phase>,U.<phase>) (backward as shipped, or Euler)
# --max-dt DT   controlDict's maxDeltaT (the case ships 7.5e-3; maxCo 0.5 still applies)
# --threads N   RAYON_NUM_THREADS of the runs (default: rayon's, one per core; 1 with
#               --side-by-side)
# --side-by-side  run the variants at the same time instead of one after another (e.g.
#               --variants "rotorStator staticRotor": 2 runs of 1 thread on 2 cores), so that
#               the machine's drift falls on all of them alike: the wall-time ratios to quote
# --rounds N    run the variants N times in turn (round 1 as always, rounds 2..N in
#               WORK/rounds/<r>/<variant>, each from a fresh case) and print each round's
#               wall times, the round-by-round ratios rotor/stator / sliding wall and
#               rotor/stator / static rotor with their medians (this machine drifts by
#               ±10-20 % between runs minutes apart, so a single pair's ratio is noise), and
#               whether each repeat's end-time fields are byte-identical to round 1's
# --fluctuation-coeff C  SrivastavaSundaresan's fluctuationCoeff (the q_p^2 coefficient of the
#               frictional denominator; the case ships 0, the seed's is 8/3)
# --refine N    every cell count of the drum mesh times N (N = 2: four times the cells; the
#               mesh convergence of the profiles)
# --compare-with DIR  also compare each variant's profiles with DIR/<variant>/profile.csv
#               (an earlier run, e.g. at another time step: the time-step convergence)
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
end=40; ts=30; work=/tmp/granfoam-drum-numerical; variants="slidingWall rotorStator staticRotor mrf"
maxdt=""; threads=""; other=""; fcoeff=""; outer=""; side_by_side=0; rounds=1; psmoother=""; utol=""; ptol=""; subcycles=""; ddtu=""; divu=""
while [ $# -gt 0 ]; do
  case "$1" in
    --end) end="$2"; shift 2 ;;
    --sample-time) ts="$2"; shift 2 ;;
    --work) work="$2"; shift 2 ;;
    --variants) variants="$2"; shift 2 ;;
    --max-dt) maxdt="$2"; shift 2 ;;
    --outer) outer="$2"; shift 2 ;;
    --p-smoother) psmoother="$2"; shift 2 ;;
    --u-tolerance) utol="$2"; shift 2 ;;
    --p-tolerance) ptol="$2"; shift 2 ;;
    --alpha-subcycles) subcycles="$2"; shift 2 ;;
    --ddt-u) ddtu="$2"; shift 2 ;;
    --div-u) divu="$2"; shift 2 ;;
    --threads) threads="$2"; shift 2 ;;
    --side-by-side) side_by_side=1; shift ;;
    --rounds) rounds="$2"; shift 2 ;;
    --compare-with) other="$2"; shift 2 ;;
    --fluctuation-coeff) fcoeff="$2"; shift 2 ;;
    --refine) export DRUM_REFINE="$2"; shift 2 ;;
    *) echo "unknown option $1" >&2; exit 2 ;;
  esac
done
gf="${GRANFOAM:-$root/target/release/granfoam}"  # GRANFOAM=path runs another build
[ -x "$gf" ] || (cd "$root" && cargo build --release)
mkdir -p "$work"
set_count() { # FILE KEY N: replace the integer of a 'KEY N;' entry, check it took
  sed -i -E "s/^(\s*$2\s+)[0-9]+;/\1$3;/" "$1"
  grep -Eq "^\s*$2\s+$3;" "$1" || { echo "drum-numerical: $2 not set in $1" >&2; exit 2; }
}
prepare_variant() { # variant [DIR]: the case in DIR (default WORK/<variant>)
  local v="$1" d="${2:-$work/$1}"
  "$root/foam-cases/drum-numerical/prepare.sh" "$d" "$v" "$end" > /dev/null
  [ -n "$maxdt" ] && sed -i "s/^maxDeltaT .*/maxDeltaT       $maxdt;/" "$d/system/controlDict"
  [ -z "$outer" ] || set_count "$d/system/fvSolution" nOuterCorrectors "$outer"
  if [ -n "$psmoother" ]; then
    sed -i -E "/^\s*p_rgh\s*$/,/\}/ s/^(\s*smoother\s+)[A-Za-z]+;/\1$psmoother;/" "$d/system/fvSolution"
    grep -A6 -E "^\s*p_rgh\s*$" "$d/system/fvSolution" | grep -Eq "^\s*smoother\s+$psmoother;" \
      || { echo "drum-numerical: p_rgh smoother not set" >&2; exit 2; }
  fi
  set_tolerance() { # ENTRY-REGEX TOL: the tolerance line of that solvers entry, check it took
    sed -i -E "/^\s*$1\s*$/,/\}/ s/^(\s*tolerance\s+)[0-9.eE+-]+;/\1$2;/" "$d/system/fvSolution"
    grep -A14 -E "^\s*$1\s*$" "$d/system/fvSolution" | grep -Eq "^\s*tolerance\s+$2;" \
      || { echo "drum-numerical: tolerance of $1 not set" >&2; exit 2; }
  }
  [ -z "$utol" ] || set_tolerance '"U\.\*"' "$utol"
  [ -z "$ptol" ] || set_tolerance 'p_rgh' "$ptol"
  [ -z "$subcycles" ] || set_count "$d/system/fvSolution" nAlphaSubCycles "$subcycles"
  if [ -n "$divu" ]; then
    sed -i -E "s/^(\s*\"div\\\\\(alphaRhoPhi\.\*,U\.\*\\\\\)\"\s+Gauss )[^;]+;/\1$divu;/" "$d/system/fvSchemes"
    grep -qE "alphaRhoPhi.*U.*Gauss $divu;" "$d/system/fvSchemes" \
      || { echo "drum-numerical: div(alphaRhoPhi.*,U.*) not set" >&2; exit 2; }
  fi
  if [ -n "$ddtu" ]; then
    sed -i -E "s/^(\s*ddt\(alpha\.[a-z]+,thermo:rho\.[a-z]+,U\.[a-z]+\)\s+)[A-Za-z]+;/\1$ddtu;/" "$d/system/fvSchemes"
    [ "$(grep -cE "^\s*ddt\(alpha\.[a-z]+,thermo:rho\.[a-z]+,U\.[a-z]+\)\s+$ddtu;" "$d/system/fvSchemes")" = 2 ] \
      || { echo "drum-numerical: ddt scheme not set" >&2; exit 2; }
  fi
  [ -n "$fcoeff" ] && sed -i "s/^\(\s*fluctuationCoeff\s\+\)[^;]*;/\1$fcoeff;/" "$d/constant/turbulenceProperties.particles"
  return 0
}
run_variant() { # variant [DIR]: run it, its wall time to DIR/wall.txt (default WORK/<variant>)
  local d="${2:-$work/$1}" t0 t1
  t0=$(date +%s.%N)
  if [ -n "$threads" ]; then
    (cd "$d" && RAYON_NUM_THREADS="$threads" "$gf" run -case . > log.granfoam 2>&1)
  else
    (cd "$d" && "$gf" run -case . > log.granfoam 2>&1)
  fi
  t1=$(date +%s.%N)
  echo "$t1 - $t0" | bc > "$d/wall.txt"
}
for v in $variants; do prepare_variant "$v"; done
if [ "$side_by_side" = 1 ]; then
  # all variants at once, so that the machine's drift (±15 % over minutes here) falls on
  # all of them alike; their ratios are then comparable, their absolute times are not
  # those of a run alone
  [ -n "$threads" ] || threads=1
  pids=()
  for v in $variants; do run_variant "$v" & pids+=($!); done
  for p in "${pids[@]}"; do wait "$p"; done
else
  for v in $variants; do run_variant "$v"; done
fi
for v in $variants; do
  d="$work/$v"
  w=$(cat "$d/wall.txt")
  ref=730; [ "$v" = slidingWall ] || [ "$v" = staticRotor ] && ref=590
  echo "$v: $end s physical in $w s wall; seed table 3 ($ref s) / granfoam = $(echo "scale=2; $ref * $end / 40 / $w" | bc)"
  grep 'alpha.particles min' "$d/log.granfoam" | tail -1
  # the linear solvers' work over the run, from the log
  awk -v v="$v" '
    function it(l) { sub(/.*No Iterations /, "", l); return l + 0 }
    /Solving for p_rgh/ { np++; ip += it($0) }
    /Solving for alpha\./ { na++; ia += it($0) }
    /Solving for Theta\./ { nt++; ith += it($0) }
    /Solving for U\./ { nu++; iu += it($0) }
    END { printf "%s: iterations a solve: p_rgh %.2f, alpha %.2f, Theta %.2f, U %.2f\n", v,
          np ? ip / np : 0, na ? ia / na : 0, nt ? ith / nt : 0, nu ? iu / nu : 0 }' "$d/log.granfoam"
  # p_rgh by quarter of the run: V-cycles a solve and the step-start residual (geometric
  # mean), where a moving interface's pattern noise shows against the static meshes
  awk -v v="$v" -v end="$end" '
    /^Time = / { q = int(4 * $3 / end); if (q > 3) q = 3 }
    /Solving for p_rgh/ {
      l = $0; sub(/.*Initial residual = /, "", l); r = l + 0
      l = $0; sub(/.*No Iterations /, "", l)
      n[q]++; it[q] += l + 0; if (r > 0) { lr[q] += log(r); nr[q]++ } }
    END { printf "%s: p_rgh by quarter of the run: V-cycles a solve", v
          for (q = 0; q < 4; q++) printf " %.2f", n[q] ? it[q] / n[q] : 0
          printf "; step-start residual"
          for (q = 0; q < 4; q++) printf " %.2g", nr[q] ? exp(lr[q] / nr[q]) : 0
          printf "\n" }' "$d/log.granfoam"
  "$gf" sample --case "$d" --time "$ts" -f alpha.particles -f U.particles \
    --start "0 0 0.005" --end "0.1199 0 0.005" --points 121 -o "$d/profile.csv"
  # one second earlier: how fast the profile still changes at the sampling time
  tp=$(echo "$ts - 1" | bc)
  if [ -d "$d/$tp" ]; then
    "$gf" sample --case "$d" --time "$tp" -f alpha.particles -f U.particles \
      --start "0 0 0.005" --end "0.1199 0 0.005" --points 121 -o "$d/profile-before.csv" > /dev/null
  fi
done
if [ "$rounds" -gt 1 ]; then
  [ "$side_by_side" = 0 ] || { echo "drum-numerical: --rounds runs one after another, not with --side-by-side" >&2; exit 2; }
  # shellcheck source=scripts/bench-lib.sh
  . "$root/scripts/bench-lib.sh"
  for r in $(seq 2 "$rounds"); do
    for v in $variants; do
      prepare_variant "$v" "$work/rounds/$r/$v"
      run_variant "$v" "$work/rounds/$r/$v"
    done
  done
  last=$(ls "$work/${variants%% *}" | grep -E '^[0-9.e+-]+$' | sort -g | tail -1)
  for v in $variants; do
    walls="$(cat "$work/$v/wall.txt")"; same="yes"
    for r in $(seq 2 "$rounds"); do
      walls="$walls $(cat "$work/rounds/$r/$v/wall.txt")"
      for f in "$work/$v/$last"/*; do
        [ -f "$f" ] || continue
        cmp -s "$f" "$work/rounds/$r/$v/$last/$(basename "$f")" || same="no (round $r, $(basename "$f"))"
      done
    done
    # shellcheck disable=SC2086
    echo "$v: wall s by round: $walls (min median $(stats $walls)); fields at $last byte-identical to round 1: $same"
  done
  ratios() { # A B: the round-by-round ratios A / B and their median
    local a b r list=""
    for r in $(seq 1 "$rounds"); do
      if [ "$r" = 1 ]; then a=$(cat "$work/$1/wall.txt"); b=$(cat "$work/$2/wall.txt")
      else a=$(cat "$work/rounds/$r/$1/wall.txt"); b=$(cat "$work/rounds/$r/$2/wall.txt"); fi
      list="$list $(echo "scale=3; $a / $b" | bc)"
    done
    # shellcheck disable=SC2086
    echo "$1 / $2 wall time by round:$list; median $(stats $list | awk '{ print $2 }') (target <= 1.05, issue 6)"
  }
  if [[ " $variants " == *" rotorStator "* && " $variants " == *" slidingWall "* ]]; then
    ratios rotorStator slidingWall
  fi
  if [[ " $variants " == *" rotorStator "* && " $variants " == *" staticRotor "* ]]; then
    ratios rotorStator staticRotor
  fi
fi
if [ -f "$work/rotorStator/wall.txt" ] && [ -f "$work/slidingWall/wall.txt" ]; then
  rs=$(cat "$work/rotorStator/wall.txt"); sw=$(cat "$work/slidingWall/wall.txt")
  echo "rotorStator / slidingWall wall time: $(echo "scale=3; $rs / $sw" | bc)" \
    "(the rotor/stator overhead; target <= 1.05, issue 6)"
fi
if [ -f "$work/rotorStator/wall.txt" ] && [ -f "$work/staticRotor/wall.txt" ]; then
  rs=$(cat "$work/rotorStator/wall.txt"); sr=$(cat "$work/staticRotor/wall.txt")
  echo "rotorStator / staticRotor wall time: $(echo "scale=3; $rs / $sr" | bc)" \
    "(the cost of the motion on the same mesh; target <= 1.05, issue 6)"
fi
py="$root/converters/.venv/bin/python"; [ -x "$py" ] || py=python3
"$py" - "$work" "$other" $variants <<'PY'
import csv, math, os, sys
work, other, vs = sys.argv[1], sys.argv[2], sys.argv[3:]
def load(v, work=work, name="profile.csv"):
    with open(f"{work}/{v}/{name}") as f:
        r = list(csv.DictReader(f))
    return [float(x["alpha.particles"]) for x in r], [float(x["U.particles_1"]) for x in r]
p = {v: load(v) for v in vs}
def l2(a, b):
    return math.sqrt(sum((x - y) ** 2 for x, y in zip(a, b)) / sum(y * y for y in b))
for i, a in enumerate(vs):
    for b in vs[i + 1:]:
        print(f"{a} vs {b}: relative L2 alpha_p {100 * l2(p[a][0], p[b][0]):.3f} %, u_theta {100 * l2(p[a][1], p[b][1]):.3f} %")
for a, b, what in (("rotorStator", "staticRotor", "the two methods on the same mesh"),
                   ("rotorStator", "slidingWall", "each method on its own mesh")):
    if a in p and b in p:
        la, lu = 100 * l2(p[a][0], p[b][0]), 100 * l2(p[a][1], p[b][1])
        ok = "met" if max(la, lu) <= 2.0 else "NOT met"
        print(f"{what} ({a} vs {b}): alpha_p {la:.2f} %, u_theta {lu:.2f} % (target <= 2 %: {ok})")
for v in vs:
    if os.path.exists(f"{work}/{v}/profile-before.csv"):
        qa, qu = load(v, name="profile-before.csv")
        print(f"{v}: the profile's change over the second before the sampling time: alpha_p {100 * l2(qa, p[v][0]):.2f} %, u_theta {100 * l2(qu, p[v][1]):.2f} % (the settling front still moves; differences between runs are partly a phase of it)")
for v in vs:
    if other and os.path.exists(f"{other}/{v}/profile.csv"):
        q = load(v, other)
        print(f"{v} vs {other}/{v}: relative L2 alpha_p {100 * l2(p[v][0], q[0]):.3f} %, u_theta {100 * l2(p[v][1], q[1]):.3f} %")
PY
"$py" "$root/converters/drum_report.py" --v1 "$work" --v1-variants "$variants" --out "$work/report"
