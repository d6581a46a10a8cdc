# shellcheck shell=bash
# scripts/openfoam-env.sh -- put the Debian OpenFOAM (v1912) environment into
# the calling shell.  Meant to be *sourced*:
#
#     source scripts/openfoam-env.sh            # from scripts, tests, CI
#
# Why this wrapper exists:
#   * Debian's /usr/share/openfoam/etc/bashrc expects WM_PROJECT_DIR to be set
#     beforehand (the package installs to /usr/share/openfoam, binaries and
#     libraries to /usr/bin and /usr/lib, so the usual $HOME/OpenFOAM layout is
#     not there).
#   * That bashrc references unset variables (e.g. WM_THIRD_PARTY_DIR), calls
#     helper programs that Debian does not ship (bin/foamEtcFile,
#     bin/foamCleanPath) and returns non-zero.  Under a caller running with
#     `set -eu` (or `set -o pipefail`) that kills the caller.  We therefore
#     save the caller's shell options, relax them while sourcing, throw away
#     the bashrc's harmless stderr noise, and restore the options afterwards.
#   * The OpenFOAM utilities in /usr/bin (blockMesh, checkMesh, ...) work even
#     when the bashrc is missing or half-broken, as long as WM_PROJECT_DIR
#     points at the etc/ folder; so a failing bashrc is not fatal here.
#
# After sourcing, OPENFOAM_AVAILABLE=1 if checkMesh is on PATH, else 0.
# Set OPENFOAM_ENV_VERBOSE=1 to see the bashrc's own messages.

export WM_PROJECT_DIR="${WM_PROJECT_DIR:-/usr/share/openfoam}"

# `set +o` prints commands that restore every `set -o` option; errexit is
# recorded from $- because command substitution does not inherit -e.
__gf_saved_opts="$(set +o)"
case $- in *e*) __gf_saved_opts="$__gf_saved_opts; set -e" ;; esac
set +e +u
set +o pipefail 2>/dev/null || true

if [ -r "$WM_PROJECT_DIR/etc/bashrc" ]; then
    if [ "${OPENFOAM_ENV_VERBOSE:-0}" = 1 ]; then
        # shellcheck disable=SC1091
        . "$WM_PROJECT_DIR/etc/bashrc"
    else
        # shellcheck disable=SC1091
        . "$WM_PROJECT_DIR/etc/bashrc" 2>/dev/null
    fi
fi

# Debian puts the binaries in /usr/bin; make sure that is on PATH anyway.
case ":$PATH:" in
    *:/usr/bin:*) ;;
    *) export PATH="/usr/bin:$PATH" ;;
esac

if command -v checkMesh >/dev/null 2>&1; then
    OPENFOAM_AVAILABLE=1
else
    OPENFOAM_AVAILABLE=0
fi
export OPENFOAM_AVAILABLE

eval "$__gf_saved_opts"
unset __gf_saved_opts
# Sourcing must never fail the caller.
true
