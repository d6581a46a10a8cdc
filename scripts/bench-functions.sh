#!/usr/bin/env bash
# The instructions a V1 time step spends inside given functions (valgrind's callgrind with
# --toggle-collect: only what runs inside a function matching the pattern, its callees
# included), per variant, measured as scripts/bench-instructions.sh measures a whole step:
# a restart of an earlier scripts/drum-numerical.sh run from --start to +0.1 s and to +0.2 s
# (1 thread, the team off), the difference of the two counts over the difference of their
# step counts, so the start-up drops out. Exact and reproducible where wall-time profiles of
# this machine are not; a function's inclusive figure from one profile, summed over its
# inlined parts, is not (those parts are booked to the files they come from).
#
#   scripts/bench-functions.sh --source DIR [--start T] [--variants "..."] [--work DIR]
#                              PATTERN...
#
#   --source DIR   a scripts/drum-numerical.sh work directory whose variants hold time T
#   --start T      the time to restart from (default 20)
#   --variants V   default "rotorStator slidingWall"
#   --work DIR     where the cases go (default /tmp/granfoam-bench-functions)
#   PATTERN        a callgrind function pattern (* and ? wildcards) of the demangled name,
#                  e.g. '*run::move_mesh' '*Gamg::vcycle' '*theta::solve_theta'
#                  '*TwoPhaseCase::alpha_sub_step' '*TwoPhaseCase::pressure_corrector'
#
# Prints per variant the whole step's instructions (millions) and then each pattern's and its
# share of the step. GRANFOAM=PATH measures another build.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
src=""; start=20; variants="rotorStator slidingWall"; work=/tmp/granfoam-bench-functions
patterns=()
while [ $# -gt 0 ]; do
  case "$1" in
    --source) src="$2"; shift 2 ;;
    --start) start="$2"; shift 2 ;;
    --variants) variants="$2"; shift 2 ;;
    --work) work="$2"; shift 2 ;;
    -h|--help) awk 'NR > 1 && /^#/ { sub(/^# ?/, ""); print; next } NR > 1 { exit }' "$0"; exit 0 ;;
    -*) echo "bench-functions: unknown option $1" >&2; exit 2 ;;
    *) patterns+=("$1"); shift ;;
  esac
done
[ -n "$src" ] || { echo "bench-functions: --source DIR is required" >&2; exit 2; }
[ ${#patterns[@]} -ge 1 ] || { echo "bench-functions: name at least one function pattern" >&2; exit 2; }
command -v valgrind > /dev/null || bash "$root/scripts/install-system-deps.sh" valgrind
gf="${GRANFOAM:-$root/target/release/granfoam}"
[ -x "$gf" ] || (cd "$root" && cargo build --release)
rm -rf "$work"; mkdir -p "$work"
# shellcheck source=scripts/bench-lib.sh
. "$root/scripts/bench-lib.sh"
one() { # variant index end: a callgrind run to END (index 0: the whole run, i: pattern i)
  local v="$1" i="$2" e="$3" d="$work/$1-$2-$3" toggle=()
  [ "$i" -eq 0 ] || toggle=("--toggle-collect=${patterns[$((i - 1))]}")
  prepare_window "$src/$v" "$start" "$e" "$d"
  (cd "$d" && RAYON_NUM_THREADS=1 GRANFOAM_TEAM=0 valgrind --tool=callgrind \
      "${toggle[@]}" --callgrind-out-file=cg.out "$gf" run -case . > log 2> vg.err) \
    || { echo "bench-functions: $v to $e failed" >&2; tail -5 "$d/log" >&2; exit 1; }
  grep -o 'Collected : [0-9]*' "$d/vg.err" | awk '{ print $3 }' > "$d/ir"
  grep -c '^Time =' "$d/log" > "$d/steps"
}
e1=$(echo "$start + 0.1" | bc); e2=$(echo "$start + 0.2" | bc)
for v in $variants; do
  [ -d "$src/$v/$start" ] || { echo "bench-functions: no $src/$v/$start" >&2; exit 2; }
  for i in $(seq 0 ${#patterns[@]}); do
    # the two windows side by side (the counts do not depend on what else runs)
    one "$v" "$i" "$e1" & p=$!
    one "$v" "$i" "$e2"
    wait $p
  done
  per_step() { # index
    local a="$work/$v-$1-$e1" b="$work/$v-$1-$e2"
    echo "scale=3; ($(cat "$b/ir") - $(cat "$a/ir")) / ($(cat "$b/steps") - $(cat "$a/steps")) / 1000000" | bc
  }
  whole=$(per_step 0)
  echo "$v: $whole M instructions a step (t = $start s, 1 thread)"
  for i in $(seq 1 ${#patterns[@]}); do
    m=$(per_step "$i")
    echo "$v:   ${patterns[$((i - 1))]}: $m M a step, $(echo "scale=1; 100 * $m / $whole" | bc) %"
  done
done
