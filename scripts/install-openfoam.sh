#!/usr/bin/env bash
# scripts/install-openfoam.sh -- install Debian's OpenFOAM (v1912) and its
# tutorials.  Idempotent: does nothing when /usr/bin/checkMesh already exists.
# Needs root (or sudo) and access to Debian's package archive.
set -euo pipefail

if [ -x /usr/bin/checkMesh ]; then
    echo "install-openfoam: /usr/bin/checkMesh present, nothing to do"
    exit 0
fi

SUDO=""
if [ "$(id -u)" != 0 ]; then
    SUDO="sudo"
fi

export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update
$SUDO apt-get install -y openfoam openfoam-examples

if [ ! -x /usr/bin/checkMesh ]; then
    echo "install-openfoam: checkMesh still missing after install" >&2
    exit 1
fi
echo "install-openfoam: done"
