#!/usr/bin/env bash
# Two runs sharing the cores: per build, two copies of the same V1 restart window started at
# once (each with --threads threads, 2 by default: on a 2-core machine 4 threads for 2
# cores), N rounds, the builds in turn; prints the wall seconds of each pair (both
# finished), their minimum and median, and the median of the round-by-round ratios to the
# first build. What it checks: that a build's own threads (the two-thread team of
# src/linear/team.rs, which spins between jobs) do not slow down a machine that another run
# already keeps busy. A restart window of a scripts/drum-numerical.sh run, as in
# scripts/bench-builds.sh.
#
#   scripts/bench-contention.sh --source DIR [--start T] [--length S] [--variant V]
#                               [--rounds N] [--threads N] [--work DIR] BUILD...
#
#   --source DIR   a scripts/drum-numerical.sh work directory whose variant holds time T
#   --start T      default 20;  --length S  default 1 (s of physical time a run)
#   --variant V    default rotorStator;  --rounds N  default 5;  --threads N  default 2
#   --work DIR     default /tmp/granfoam-bench-contention
#   BUILD...       granfoam executables, or scripts that exec one (e.g. with GRANFOAM_TEAM=0)
set -euo pipefail
src=""; start=20; length=1; variant=rotorStator; rounds=5; threads=2
work=/tmp/granfoam-bench-contention
builds=()
while [ $# -gt 0 ]; do
  case "$1" in
    --source) src="$2"; shift 2 ;;
    --start) start="$2"; shift 2 ;;
    --length) length="$2"; shift 2 ;;
    --variant) variant="$2"; shift 2 ;;
    --rounds) rounds="$2"; shift 2 ;;
    --threads) threads="$2"; shift 2 ;;
    --work) work="$2"; shift 2 ;;
    -h|--help) awk 'NR > 1 && /^#/ { sub(/^# ?/, ""); print; next } NR > 1 { exit }' "$0"; exit 0 ;;
    -*) echo "bench-contention: unknown option $1" >&2; exit 2 ;;
    *) builds+=("$1"); shift ;;
  esac
done
[ -n "$src" ] || { echo "bench-contention: --source DIR is required" >&2; exit 2; }
[ ${#builds[@]} -ge 1 ] || { echo "bench-contention: name at least one build" >&2; exit 2; }
[ -d "$src/$variant/$start" ] || { echo "bench-contention: no $src/$variant/$start" >&2; exit 2; }
for b in "${builds[@]}"; do
  [ -x "$b" ] || { echo "bench-contention: $b is not an executable" >&2; exit 2; }
done
end=$(echo "$start + $length" | bc)
rm -rf "$work"; mkdir -p "$work"
# shellcheck source=scripts/bench-lib.sh
. "$(cd "$(dirname "$0")" && pwd)/bench-lib.sh"
declare -A times=()
for r in $(seq "$rounds"); do
  for i in "${!builds[@]}"; do
    for k in 0 1; do
      prepare_window "$src/$variant" "$start" "$end" "$work/run-$k"
    done
    s=$(date +%s.%N)
    pids=()
    for k in 0 1; do
      (cd "$work/run-$k" && RAYON_NUM_THREADS=$threads "${builds[$i]}" run -case . > log 2>&1) &
      pids+=($!)
    done
    for p in "${pids[@]}"; do
      wait "$p" || { echo "bench-contention: ${builds[$i]} failed" >&2; exit 1; }
    done
    e=$(date +%s.%N)
    times[$i]="${times[$i]:-} $(echo "$e - $s" | bc)"
  done
done
for i in "${!builds[@]}"; do
  read -r mn md <<< "$(stats ${times[$i]})"
  pair=$(round_ratio "${times[$i]}" "${times[0]}")
  printf '%s %s, two runs at once of %s thread(s) each: min %s s, median %s s, round by round %s of the first build (pairs:%s)\n' \
    "$variant" "${builds[$i]}" "$threads" "$mn" "$md" "$pair" "${times[$i]}"
done
