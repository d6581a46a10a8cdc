#!/usr/bin/env bash
# Wall time of two or more granfoam builds on the same V1 restart window, run in turn (one
# build after another, N rounds), 1 thread unless told: the machine's drift (up to 2x within minutes here)
# falls on every build alike, and the minimum and the median over the rounds are the figures
# to compare. A restart window of a scripts/drum-numerical.sh run, as in
# scripts/bench-instructions.sh.
#
#   scripts/bench-builds.sh --source DIR [--start T] [--length S] [--variants "..."]
#                           [--rounds N] [--threads N] [--work DIR] BUILD...
#
#   --source DIR   a scripts/drum-numerical.sh work directory whose variants hold time T
#   --start T      the time to restart from (default 20)
#   --length S     seconds of physical time a run (default 1: ~133 steps)
#   --variants V   default "rotorStator slidingWall"
#   --rounds N     default 5
#   --threads N    RAYON_NUM_THREADS of the runs (default 1)
#   --work DIR     default /tmp/granfoam-bench-builds
#   BUILD...       granfoam executables (e.g. a copy of target/release/granfoam of each
#                  commit: git stash / git checkout, cargo build --release, cp)
#
# Prints, per variant and build, the wall seconds of each round, their minimum and median,
# each build's minimum and median against the first build's, the median of its round-by-round
# ratios to the first build (each round's runs follow one another within seconds, so the
# drift falls mostly on both alike: the steadiest of the three figures), the median CPU use (cores busy,
# from /usr/bin/time: what a build's threads add), and whether the fields it wrote are
# byte-identical to the first build's (every file of every time directory it wrote).
set -euo pipefail
src=""; start=20; length=1; variants="rotorStator slidingWall"; rounds=5
work=/tmp/granfoam-bench-builds; threads=1
builds=()
while [ $# -gt 0 ]; do
  case "$1" in
    --source) src="$2"; shift 2 ;;
    --start) start="$2"; shift 2 ;;
    --length) length="$2"; shift 2 ;;
    --variants) variants="$2"; shift 2 ;;
    --rounds) rounds="$2"; shift 2 ;;
    --threads) threads="$2"; shift 2 ;;
    --work) work="$2"; shift 2 ;;
    -h|--help) awk 'NR > 1 && /^#/ { sub(/^# ?/, ""); print; next } NR > 1 { exit }' "$0"; exit 0 ;;
    -*) echo "bench-builds: unknown option $1" >&2; exit 2 ;;
    *) builds+=("$1"); shift ;;
  esac
done
[ -n "$src" ] || { echo "bench-builds: --source DIR is required" >&2; exit 2; }
[ ${#builds[@]} -ge 1 ] || { echo "bench-builds: name at least one build" >&2; exit 2; }
for b in "${builds[@]}"; do
  [ -x "$b" ] || { echo "bench-builds: $b is not an executable" >&2; exit 2; }
done
[ -x /usr/bin/time ] || bash "$(cd "$(dirname "$0")" && pwd)/install-system-deps.sh" time
end=$(echo "$start + $length" | bc)
rm -rf "$work"; mkdir -p "$work"
# shellcheck source=scripts/bench-lib.sh
. "$(cd "$(dirname "$0")" && pwd)/bench-lib.sh"
for v in $variants; do
  [ -d "$src/$v/$start" ] || { echo "bench-builds: no $src/$v/$start" >&2; exit 2; }
  declare -A times=() cpus=()
  for r in $(seq "$rounds"); do
    for i in "${!builds[@]}"; do
      d="$work/$v-$i"
      prepare_window "$src/$v" "$start" "$end" "$d"
      s=$(date +%s.%N)
      (cd "$d" && RAYON_NUM_THREADS=$threads /usr/bin/time -f "%P" -o cpu \
        "${builds[$i]}" run -case . > log 2>&1) \
        || { echo "bench-builds: ${builds[$i]} failed on $v" >&2; tail -5 "$d/log" >&2; exit 1; }
      e=$(date +%s.%N)
      times[$i]="${times[$i]:-} $(echo "$e - $s" | bc)"
      cpus[$i]="${cpus[$i]:-} $(tr -d '%' < "$d/cpu" | awk '{ print $1 / 100 }')"
    done
  done
  read -r min0 med0 <<< "$(stats ${times[0]})"
  for i in "${!builds[@]}"; do
    read -r mn md <<< "$(stats ${times[$i]})"
    read -r _ cpu <<< "$(stats ${cpus[$i]})"
    same="the first build"
    if [ "$i" -gt 0 ]; then
      same="yes"
      for t in "$work/$v-0"/*/; do
        t=$(basename "$t")
        case "$t" in system|constant|"$start") continue ;; esac
        diff -rq "$work/$v-0/$t" "$work/$v-$i/$t" > /dev/null 2>&1 || same="NO (time $t)"
      done
    fi
    pair=$(round_ratio "${times[$i]}" "${times[0]}")
    printf '%s %s: min %s s, median %s s (against the first: %s / %s, round by round %s; rounds:%s); %s cores busy; fields byte-identical: %s\n' \
      "$v" "${builds[$i]}" "$mn" "$md" "$(echo "scale=3; $mn / $min0" | bc)" \
      "$(echo "scale=3; $md / $med0" | bc)" "$pair" "${times[$i]}" "$cpu" "$same"
  done
  unset times cpus
done
