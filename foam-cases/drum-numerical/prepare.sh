#!/usr/bin/env bash
# Prepare a run directory of the V1 numerical drum (SPEC §6) from the shipped dictionaries.
#   foam-cases/drum-numerical/prepare.sh DIR [slidingWall] [endTime]
# slidingWall (the default): the conformal drum mesh (granfoam mesh drum --conformal), the
# wall turning at 1.21 rad/s (rotatingWallVelocity on both phases).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
dir="$1"; variant="${2:-slidingWall}"; end="${3:-}"
gf="${GRANFOAM:-$here/../../target/release/granfoam}"
rm -rf "$dir"; mkdir -p "$dir"
cp -r "$here/0" "$here/constant" "$here/system" "$dir/"
case "$variant" in
  slidingWall) "$gf" mesh drum --conformal -case "$dir" >/dev/null ;;
  *) echo "unknown variant '$variant' (valid: slidingWall)" >&2; exit 2 ;;
esac
if [ -n "$end" ]; then
  sed -i "s/^endTime .*/endTime         $end;/" "$dir/system/controlDict"
fi
echo "prepared $dir ($variant)"
