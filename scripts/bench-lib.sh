# Shared pieces of the wall-time benchmarks (sourced by scripts/bench-builds.sh and
# scripts/bench-contention.sh).

# stats VALUES... -> "min median"
stats() {
  printf '%s\n' "$@" | sort -g | awk '{ v[NR] = $1 } END {
    m = (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2; printf "%.3f %.3f", v[1], m }'
}

# round_ratio "TIMES" "FIRST_TIMES" -> the median of the round-by-round ratios TIMES / FIRST
round_ratio() {
  # shellcheck disable=SC2086
  stats $(paste <(printf '%s\n' $1) <(printf '%s\n' $2) | awk '{ print $1 / $2 }') \
    | awk '{ print $2 }'
}

# prepare_window SRC_CASE START END DIR: a restart window of SRC_CASE from START to END in DIR
prepare_window() {
  rm -rf "$4"; mkdir -p "$4"
  cp -r "$1/system" "$1/constant" "$1/$2" "$4/"
  sed -i -E "s/^endTime .*/endTime $3;/; s/^startFrom .*/startFrom latestTime;/" \
    "$4/system/controlDict"
}
