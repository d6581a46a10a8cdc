#!/usr/bin/env bash
# What keeps the second core idle: perf call graphs of a V1 restart window at 2 threads
# (as scripts/bench-builds.sh's windows, a restart of a scripts/drum-numerical.sh run), and
# per variant the share of the time loop's thread that runs outside every two-part section
# (the team's halves, par::join, rayon::join), by phase of the step, with the serial samples'
# functions and the other threads' load (scripts/thread-profile.py). The serial share bounds
# what kernel-by-kernel threading can give: a step cannot take less than its serial part.
#
#   scripts/profile-threads.sh --source DIR [--start T] [--length S] [--variants "..."]
#                              [--threads N] [--freq HZ] [--work DIR]
#
#   --source DIR   a scripts/drum-numerical.sh work directory whose variants hold time T
#   --start T      the time to restart from (default 20)
#   --length S     seconds of physical time (default 1: ~133 steps)
#   --variants V   default "rotorStator slidingWall"
#   --threads N    RAYON_NUM_THREADS (default 2)
#   --freq HZ      perf's sampling frequency (default 2000)
#   --work DIR     default /tmp/granfoam-profile-threads
#
# The profiled build is target/frame-pointers/release/granfoam, built here with frame
# pointers (perf's call graphs walk them; the shipped build's DWARF unwinding loses deep
# stacks), unless GRANFOAM=PATH names another (built with frame pointers too). perf is
# installed by scripts/install-system-deps.sh linux-perf where it is missing; where the
# kernel forbids sampling (perf_event_paranoid), run as root. The figures are sample counts
# of one run: repeat for their spread (~1 % of the thread at 2000 Hz over a 1-s window).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
src=""; start=20; length=1; variants="rotorStator slidingWall"; threads=2; freq=2000
work=/tmp/granfoam-profile-threads
while [ $# -gt 0 ]; do
  case "$1" in
    --source) src="$2"; shift 2 ;;
    --start) start="$2"; shift 2 ;;
    --length) length="$2"; shift 2 ;;
    --variants) variants="$2"; shift 2 ;;
    --threads) threads="$2"; shift 2 ;;
    --freq) freq="$2"; shift 2 ;;
    --work) work="$2"; shift 2 ;;
    -h|--help) awk 'NR > 1 && /^#/ { sub(/^# ?/, ""); print; next } NR > 1 { exit }' "$0"; exit 0 ;;
    *) echo "profile-threads: unknown option $1" >&2; exit 2 ;;
  esac
done
[ -n "$src" ] || { echo "profile-threads: --source DIR is required" >&2; exit 2; }
command -v perf > /dev/null || bash "$root/scripts/install-system-deps.sh" linux-perf
gf="${GRANFOAM:-}"
if [ -z "$gf" ]; then
  (cd "$root" && RUSTFLAGS="-C force-frame-pointers=yes" \
    cargo build --release --target-dir target/frame-pointers >&2)
  gf="$root/target/frame-pointers/release/granfoam"
fi
gf="$(realpath "$gf")"  # (the runs start in their case directories)
[ -x "$gf" ] || { echo "profile-threads: no executable $gf" >&2; exit 2; }
rm -rf "$work"; mkdir -p "$work"
# shellcheck source=scripts/bench-lib.sh
. "$root/scripts/bench-lib.sh"
end=$(echo "$start + $length" | bc)
for v in $variants; do
  [ -d "$src/$v/$start" ] || { echo "profile-threads: no $src/$v/$start" >&2; exit 2; }
  d="$work/$v"
  prepare_window "$src/$v" "$start" "$end" "$d"
  (cd "$d" && RAYON_NUM_THREADS="$threads" perf record -q -F "$freq" -g -o perf.data \
      "$gf" run -case . > log 2> perf.err) \
    || { echo "profile-threads: $v failed" >&2; tail -n 5 "$d/log" "$d/perf.err" >&2; exit 1; }
  echo "== $v ($threads threads, t = $start to $end s)"
  perf script -i "$d/perf.data" -F tid,ip,sym 2> /dev/null | python3 "$root/scripts/thread-profile.py"
done
