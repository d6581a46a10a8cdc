#!/usr/bin/env bash
# The cost of a V1 time step in instructions (valgrind's callgrind), per variant of
# foam-cases/drum-numerical, restarted from a written time of an earlier
# scripts/drum-numerical.sh run: a measure of the work of a step that does not drift with the
# machine, unlike wall time (this machine's speed drifts by up to 55 % within minutes, so two
# runs one after another can reverse the order of two variants). Instructions are not time
# (cache misses and vector width are not counted), but the ratio between two variants, or two
# builds or settings of one variant, is reproducible to well under 1 %.
#
# Each variant runs twice from --start, to --start + 0.1 s and to --start + 0.2 s (1 thread,
# under callgrind, ~14 and ~27 steps); the difference of the two runs' totals over the
# difference of their step counts is the instruction count of a step, without the start-up
# (reading the case, the first stitching). The variants run two at a time.
#
#   scripts/bench-instructions.sh --source DIR [--start T] [--variants "..."] [--work DIR]
#                                 [--u-tolerance TOL] [--p-tolerance TOL]
#
#   --source DIR   a scripts/drum-numerical.sh work directory whose variants hold time T
#                  (DIR/<variant>/T)
#   --start T      the time to restart from (default 20)
#   --variants V   default "slidingWall rotorStator staticRotor"
#   --work DIR     where the cases go (default /tmp/granfoam-bench-instructions)
#   --u-tolerance TOL, --p-tolerance TOL  as scripts/drum-numerical.sh's, for all variants
#
# Prints, per variant, the instructions of a step (millions), also without libc's memset and
# memcpy, whose count is a byte count (valgrind counts each byte of a `rep stos`/`rep movs`
# as an instruction): what a byte costs depends on where the buffer lives, and for the
# 0.1-2 MB temporaries of a V1 step it is not negligible (session 26: 12 MB less memset a
# step and 3 % fewer other instructions took 7-10 % off the wall time, scripts/bench-builds.sh);
# then the p_rgh V-cycles and the particles' momentum iterations of a step; then rotorStator
# / slidingWall and rotorStator / staticRotor. GRANFOAM=PATH measures another build.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
src=""; start=20; variants="slidingWall rotorStator staticRotor"
work=/tmp/granfoam-bench-instructions; utol=""; ptol=""
while [ $# -gt 0 ]; do
  case "$1" in
    --source) src="$2"; shift 2 ;;
    --start) start="$2"; shift 2 ;;
    --variants) variants="$2"; shift 2 ;;
    --work) work="$2"; shift 2 ;;
    --u-tolerance) utol="$2"; shift 2 ;;
    --p-tolerance) ptol="$2"; shift 2 ;;
    -h|--help) awk 'NR > 1 && /^#/ { sub(/^# ?/, ""); print; next } NR > 1 { exit }' "$0"; exit 0 ;;
    *) echo "bench-instructions: unknown option $1" >&2; exit 2 ;;
  esac
done
[ -n "$src" ] || { echo "bench-instructions: --source DIR is required" >&2; exit 2; }
command -v valgrind > /dev/null || bash "$root/scripts/install-system-deps.sh" valgrind
gf="${GRANFOAM:-$root/target/release/granfoam}"
[ -x "$gf" ] || (cd "$root" && cargo build --release)
rm -rf "$work"; mkdir -p "$work"
set_tolerance() { # FILE ENTRY-REGEX TOL
  sed -i -E "/^\s*$2\s*$/,/\}/ s/^(\s*tolerance\s+)[0-9.eE+-]+;/\1$3;/" "$1"
  grep -A14 -E "^\s*$2\s*$" "$1" | grep -Eq "^\s*tolerance\s+$3;" \
    || { echo "bench-instructions: tolerance of $2 not set in $1" >&2; exit 2; }
}
one() { # variant end: a callgrind run to END, its total instructions to DIR/ir
  local v="$1" e="$2" d="$work/$1-$2"
  [ -d "$src/$v/$start" ] || { echo "bench-instructions: no $src/$v/$start" >&2; exit 2; }
  mkdir -p "$d"
  cp -r "$src/$v/system" "$src/$v/constant" "$src/$v/$start" "$d/"
  sed -i -E "s/^endTime .*/endTime $e;/; s/^startFrom .*/startFrom latestTime;/" "$d/system/controlDict"
  [ -z "$utol" ] || set_tolerance "$d/system/fvSolution" '"U\.\*"' "$utol"
  [ -z "$ptol" ] || set_tolerance "$d/system/fvSolution" 'p_rgh' "$ptol"
  (cd "$d" && RAYON_NUM_THREADS=1 valgrind --tool=callgrind --callgrind-out-file=cg.out \
      "$gf" run -case . > log 2>&1) || { echo "bench-instructions: $v to $e failed" >&2; tail -5 "$d/log" >&2; exit 1; }
  callgrind_annotate --auto=no --threshold=100 "$d/cg.out" 2> /dev/null > "$d/annotate.txt"
  awk '/PROGRAM TOTALS/ { gsub(",", "", $1); print $1 }' "$d/annotate.txt" > "$d/ir"
  # the self instructions of libc's memset/memcpy/memmove, shown apart: valgrind counts each
  # byte of a `rep stos`/`rep movs` as an instruction (a 1 MiB memset: 1.05 M instructions)
  awk '$0 ~ /:__mem(set|move|cpy)[a-z0-9_]* / && $0 !~ /=>/ { gsub(",", "", $1); s += $1 } END { print s + 0 }' \
    "$d/annotate.txt" > "$d/ir_mem"
  grep -c '^Time =' "$d/log" > "$d/steps"
}
e1=$(echo "$start + 0.1" | bc); e2=$(echo "$start + 0.2" | bc)
jobs_list=()
for v in $variants; do jobs_list+=("$v $e1" "$v $e2"); done
# two at a time (the counts do not depend on what else runs)
i=0
while [ $i -lt ${#jobs_list[@]} ]; do
  one ${jobs_list[$i]} &
  p1=$!
  if [ $((i + 1)) -lt ${#jobs_list[@]} ]; then one ${jobs_list[$((i + 1))]} & p2=$!; wait $p2; fi
  wait $p1
  i=$((i + 2))
done
declare -A per_step per_step_nm
for v in $variants; do
  a="$work/$v-$e1"; b="$work/$v-$e2"
  n=$(( $(cat "$b/steps") - $(cat "$a/steps") ))
  ir=$(( $(cat "$b/ir") - $(cat "$a/ir") ))
  im=$(( $(cat "$b/ir_mem") - $(cat "$a/ir_mem") ))
  per_step[$v]=$(echo "scale=3; $ir / $n / 1000000" | bc)
  per_step_nm[$v]=$(echo "scale=3; ($ir - $im) / $n / 1000000" | bc)
  mem=$(echo "scale=3; $im / $n / 1000000" | bc)
  vc=$(grep "Solving for p_rgh" "$b/log" | awk '{ s += $NF; n++ } END { printf "%.2f", s / n }')
  ui=$(grep "Solving for U.particlesx" "$b/log" | awk '{ s += $NF; n++ } END { printf "%.2f", s / n }')
  echo "$v: ${per_step[$v]} M instructions a step, ${per_step_nm[$v]} M without memset/memcpy ($mem M, one a byte) ($n steps from t = $start s; p_rgh $vc V-cycles, U.particles $ui iterations a step)"
done
ratio() {
  [ -n "${per_step[$1]:-}" ] && [ -n "${per_step[$2]:-}" ] && echo "$1 / $2 instructions a step: $(echo "scale=3; ${per_step[$1]} / ${per_step[$2]}" | bc) (without memset/memcpy $(echo "scale=3; ${per_step_nm[$1]} / ${per_step_nm[$2]}" | bc))"
  return 0
}
ratio rotorStator slidingWall
ratio rotorStator staticRotor
