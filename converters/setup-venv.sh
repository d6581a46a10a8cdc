#!/usr/bin/env bash
# Create converters/.venv and install converters/requirements.txt into it.
# Idempotent: an existing venv is reused; pip only installs what is missing.
#   converters/setup-venv.sh            # create / update
#   PYTHON=python3.11 converters/setup-venv.sh
#   converters/setup-venv.sh --force    # delete and recreate the venv
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
venv="$here/.venv"
req="$here/requirements.txt"
python="${PYTHON:-python3}"
# system libraries the gmsh wheel needs (libGLU, libGL, X11 client libraries, OpenMP)
GMSH_DEBS="libglu1-mesa libgl1 libopengl0 libx11-6 libxext6 libxrender1 libxcursor1 libxfixes3 libxft2 libxinerama1 libfontconfig1 libgomp1"

if [[ "${1:-}" == "--force" && -d "$venv" ]]; then
    echo "setup-venv: removing $venv (--force)"
    rm -rf "$venv"
fi

if ! command -v "$python" >/dev/null 2>&1; then
    echo "setup-venv: error: '$python' not found (set PYTHON=...)" >&2
    exit 1
fi

if [[ -x "$venv/bin/python" ]]; then
    echo "setup-venv: reusing existing venv $venv ($("$venv/bin/python" --version 2>&1))"
else
    echo "setup-venv: creating venv $venv with $("$python" --version 2>&1)"
    "$python" -m venv "$venv"
fi

stamp="$venv/.requirements.sha256"
want="$(sha256sum "$req" | cut -d' ' -f1)"
if [[ -f "$stamp" && "$(cat "$stamp")" == "$want" ]] \
    && "$venv/bin/python" -c "import meshio, numpy, gmsh, pytest, matplotlib" >/dev/null 2>&1; then
    echo "setup-venv: requirements already installed (requirements.txt unchanged), nothing to do"
else
    echo "setup-venv: installing $req"
    "$venv/bin/python" -m pip install --disable-pip-version-check -q --upgrade pip
    "$venv/bin/python" -m pip install --disable-pip-version-check -q -r "$req"
    echo "$want" > "$stamp"
    echo "setup-venv: installed:"
    "$venv/bin/python" -m pip list --disable-pip-version-check --format=freeze \
        | grep -iE '^(meshio|numpy|matplotlib|gmsh|pytest)==' | sed 's/^/  /'
fi
# the gmsh wheel links against X11/OpenGL libraries of the system
if ! err="$("$venv/bin/python" -c "import gmsh" 2>&1)"; then
    echo "setup-venv: error: the gmsh module does not load:" >&2
    echo "$err" | tail -3 | sed 's/^/  /' >&2
    echo "setup-venv: it needs these Debian packages: apt-get install -y $GMSH_DEBS" >&2
    exit 1
fi
echo "setup-venv: done; activate with: source $venv/bin/activate"
