#!/usr/bin/env bash
# System libraries the converters' Python wheels need (the gmsh wheel loads libGLU, libGL,
# X11 client libraries and OpenMP) and m4 (the blockMeshDict.m4 of the mixerVesselAMI2D
# tutorial). Idempotent: installs only what is missing.
#
#   scripts/install-system-deps.sh [PACKAGE...]
#
# PACKAGE...: only these Debian packages instead (e.g. valgrind, which
# scripts/bench-instructions.sh installs this way when it is missing).
set -euo pipefail
pkgs="libglu1-mesa libgl1 libopengl0 libx11-6 libxext6 libxrender1 libxcursor1 libxfixes3 libxft2 libxinerama1 libfontconfig1 libgomp1 python3-venv m4"
[ $# -eq 0 ] || pkgs="$*"
missing=""
for p in $pkgs; do
    dpkg -s "$p" >/dev/null 2>&1 || missing="$missing $p"
done
if [ -z "$missing" ]; then
    echo "install-system-deps: all present"
    exit 0
fi
echo "install-system-deps: installing$missing"
export DEBIAN_FRONTEND=noninteractive
apt-get update -q
apt-get install -y -q --no-install-recommends $missing
