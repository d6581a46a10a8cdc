#!/usr/bin/env bash
# tests/reference/generate.sh -- build the OpenFOAM reference meshes and
# (re)write the golden files used by granfoam's tests.
#
#   tests/reference/generate.sh [--check | --no-golden] [CASE ...]
#
#   (no option)   build every case under tests/reference/out/<case>/ and
#                 rewrite tests/reference/golden/<case>/
#   --no-golden   only build the meshes under out/ (what tests do when they
#                 need the binary / compressed copies); golden/ untouched
#   --check       build under out/ and compare the fresh checkmesh.json, V
#                 and C with golden/; exit 1 on any difference
#   CASE ...      subset of: cavity drumOgrid polyDual distorted3d
#
# Environment: GRANFOAM_REF_OUT overrides the output folder (default
# tests/reference/out, git-ignored).  Needs OpenFOAM v1912 (Debian package;
# scripts/install-openfoam.sh installs it).  Exit status 2 when OpenFOAM is
# missing, so callers can skip instead of fail.
#
# Layout of out/<case>/:
#   ascii/      the case as built: system/, constant/polyMesh (ASCII, 17
#               significant digits), constant/V, constant/C, log.* files
#   binary/     same mesh and V after foamFormatConvert with writeFormat binary
#   ascii-gz/   same mesh and V, ASCII with writeCompression on (*.gz files)
# checkMesh is run in all three copies; their parsed figures must agree.
set -euo pipefail

HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
ROOT="$(cd "$HERE/../.." && pwd)"
ALL_CASES=(cavity drumOgrid polyDual distorted3d)
MAX_GOLDEN_MESH_KB=300

mode=golden
cases=()
for arg in "$@"; do
    case "$arg" in
        --check) mode=check ;;
        --no-golden) mode=mesh ;;
        -h|--help) sed -n '2,27p' "$0"; exit 0 ;;
        -*) echo "generate.sh: unknown option $arg" >&2; exit 64 ;;
        *) cases+=("$arg") ;;
    esac
done
[ ${#cases[@]} -gt 0 ] || cases=("${ALL_CASES[@]}")

# shellcheck source=../../scripts/openfoam-env.sh
source "$ROOT/scripts/openfoam-env.sh"
if [ "${OPENFOAM_AVAILABLE:-0}" != 1 ]; then
    echo "generate.sh: OpenFOAM (checkMesh) not found; run scripts/install-openfoam.sh" >&2
    exit 2
fi

OUT="${GRANFOAM_REF_OUT:-$HERE/out}"
GOLDEN="$HERE/golden"
PARSER="$HERE/parse_checkmesh.py"
PY="${PYTHON:-python3}"

log() { printf '[generate] %s\n' "$*"; }

# run UTILITY ARGS... : run in the current case, log to log.<utility>[.<n>]
run() {
    local name="log.$1" n=1
    while [ -e "$name" ]; do n=$((n + 1)); name="log.$1.$n"; done
    if ! "$@" > "$name" 2>&1; then
        echo "generate.sh: '$*' failed in $(pwd); tail of $name:" >&2
        tail -n 30 "$name" >&2
        exit 1
    fi
}

# set_ctrl KEY VALUE : edit system/controlDict of the current case
set_ctrl() {
    foamDictionary -entry "$1" -set "$2" system/controlDict > /dev/null
}

# mesh-specific steps after blockMesh
post_blockmesh() {
    case "$1" in
        polyDual)
            # featureAngle 70 (1912 takes it as the only positional argument)
            run polyDualMesh -overwrite 70
            ;;
        distorted3d)
            run topoSet
            ;;
    esac
}

# copy_mesh SRC DST : system/ and constant/{polyMesh,V} without sets
copy_mesh() {
    mkdir -p "$2/constant/polyMesh"
    cp -r "$1/system" "$2/"
    local f
    for f in "$1"/constant/polyMesh/*; do
        [ -f "$f" ] && cp "$f" "$2/constant/polyMesh/"
    done
    cp "$1/constant/V" "$2/constant/"
}

# V / C files hold nothing host-specific; checkMesh logs do (date, host, pid)
build_case() {
    local c="$1" dir="$OUT/$1"
    [ -d "$HERE/cases/$c/system" ] || { echo "generate.sh: no case template $c" >&2; exit 64; }
    log "$c: building in $dir"
    rm -rf "$dir"
    mkdir -p "$dir/ascii"
    cp -r "$HERE/cases/$c/." "$dir/ascii/"

    (
        cd "$dir/ascii"
        set_ctrl writeFormat ascii
        set_ctrl writeCompression off
        set_ctrl writePrecision 17
        run blockMesh
        post_blockmesh "$c"
        run checkMesh
        run checkMesh -allGeometry -allTopology
        # checkMesh -allGeometry may leave sets behind; keep them out of
        # the converted copies
        run postProcess -func writeCellVolumes
        run postProcess -func writeCellCentres
        [ -f constant/V ] || { echo "generate.sh: $c: constant/V not written" >&2; exit 1; }
        "$PY" "$PARSER" log.checkMesh -o checkmesh.json
        "$PY" "$PARSER" log.checkMesh.2 -o checkmesh.allGeometry.json
    )

    # binary copy
    copy_mesh "$dir/ascii" "$dir/binary"
    (
        cd "$dir/binary"
        set_ctrl writeFormat binary
        run foamFormatConvert -constant
        # foamFormatConvert (1912) converts owner/neighbour/faces/points and
        # fields but leaves cellZones/faceZones ASCII; re-running topoSet
        # rewrites the zones (same content) in binary.  boundary is always
        # written ASCII.
        if [ -f system/topoSetDict ]; then
            run topoSet
        fi
        run checkMesh
        "$PY" "$PARSER" log.checkMesh -o checkmesh.json
    )

    # compressed ASCII copy
    copy_mesh "$dir/ascii" "$dir/ascii-gz"
    (
        cd "$dir/ascii-gz"
        set_ctrl writeCompression on
        run foamFormatConvert -constant
        [ -f constant/polyMesh/faces.gz ] || { echo "generate.sh: $c: no faces.gz" >&2; exit 1; }
        run checkMesh
        "$PY" "$PARSER" log.checkMesh -o checkmesh.json
    )

    # the three copies must give the same figures
    "$PY" - "$dir" <<'EOF'
import json, sys, os
d = sys.argv[1]
def load(p):
    j = json.load(open(os.path.join(d, p, "checkmesh.json")))
    j.pop("openfoam", None)
    return j
a = load("ascii")
for other in ("binary", "ascii-gz"):
    if load(other) != a:
        sys.exit("generate.sh: checkMesh figures of %s/%s differ from ascii" % (d, other))
EOF
    log "$c: ascii, binary and ascii-gz copies agree"
}

write_golden() {
    local c="$1" src="$OUT/$1/ascii" dst="$GOLDEN/$1"
    rm -rf "$dst"
    mkdir -p "$dst"
    cp "$src/log.checkMesh" "$dst/checkMesh.log"
    cp "$src/log.checkMesh.2" "$dst/checkMesh.allGeometry.log"
    cp "$src/checkmesh.json" "$dst/checkmesh.json"
    cp "$src/checkmesh.allGeometry.json" "$dst/checkmesh.allGeometry.json"
    cp "$src/constant/V" "$dst/V"
    cp "$src/constant/C" "$dst/C"
    local kb
    kb=$(du -sk --apparent-size --exclude=sets "$src/constant/polyMesh" | cut -f1)
    if [ "$kb" -le "$MAX_GOLDEN_MESH_KB" ]; then
        mkdir -p "$dst/polyMesh"
        local f
        for f in "$src"/constant/polyMesh/*; do
            [ -f "$f" ] && cp "$f" "$dst/polyMesh/"
        done
        log "$c: golden written (with ASCII polyMesh, ${kb} KB)"
    else
        log "$c: golden written (polyMesh ${kb} KB > ${MAX_GOLDEN_MESH_KB} KB: not copied)"
    fi
}

check_golden() {
    local c="$1"
    "$PY" - "$OUT/$c/ascii" "$GOLDEN/$c" <<'EOF'
import json, sys, os, re
src, gold = sys.argv[1:3]
bad = []
for name in ("checkmesh.json", "checkmesh.allGeometry.json"):
    a = json.load(open(os.path.join(src, name)))
    b = json.load(open(os.path.join(gold, name)))
    for j in (a, b):
        j.pop("openfoam", None)
    if a != b:
        keys = sorted(k for k in set(a) | set(b) if a.get(k) != b.get(k))
        bad.append("%s differs in %s" % (name, ", ".join(keys)))
def body(p):
    t = open(p).read()
    return t[t.index("internalField"):]
for src_name, gold_name in (("constant/V", "V"), ("constant/C", "C")):
    if body(os.path.join(src, src_name)) != body(os.path.join(gold, gold_name)):
        bad.append("%s differs" % gold_name)
if bad:
    sys.exit("generate.sh --check: %s: %s" % (gold, "; ".join(bad)))
print("[generate] %s: matches golden" % os.path.basename(gold))
EOF
}

mkdir -p "$OUT"
status=0
for c in "${cases[@]}"; do
    build_case "$c"
    case "$mode" in
        golden) write_golden "$c" ;;
        check) check_golden "$c" || status=1 ;;
        mesh) ;;
    esac
done
exit $status
