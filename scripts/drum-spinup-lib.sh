# shellcheck shell=bash
# Helpers shared by scripts/drum-spinup.sh and scripts/bench-rotating.sh (sourced).
#
#   drum_make_case DEST VARIANT END_TIME [WRITE_INTERVAL]
#
# builds a case from foam-cases/drum-spinup/ into DEST (removed first) with the mesh from
# `granfoam mesh drum`. VARIANT:
#   rotor       rotor/stator: V1 mesh (cyclicAMI pair AMI1/AMI2), dynamicMeshDict solidBody
#               rotatingMotion omega 1.21, wall movingWallVelocity (as shipped)
#   sliding     sliding wall: the --conformal mesh, no dynamicMeshDict, wall
#               rotatingWallVelocity omega 1.21 (foam-cases/drum-spinup/slidingWall/0)
#   static      rotor held static: the V1 mesh, dynamicMeshDict with omega 0, wall
#               rotatingWallVelocity omega 1.21 (same flow, same interface, no motion)
# Needs $GRANFOAM (the granfoam binary) and $DRUM_CASE (foam-cases/drum-spinup).

drum_set() { # FILE KEY VALUE: replace a top-level 'KEY value;' line
    sed -i -E "s|^($2[[:space:]]+).*;|\1$3;|" "$1"
    grep -qE "^$2[[:space:]]+$3;" "$1" || { echo "drum_set: $2 not set in $1" >&2; return 1; }
}

drum_make_case() {
    local dest="$1" variant="$2" end="$3" wi="${4:-$3}"
    rm -rf "$dest"
    mkdir -p "$dest"
    cp -r "$DRUM_CASE/system" "$DRUM_CASE/constant" "$DRUM_CASE/0" "$dest/"
    case "$variant" in
        rotor)
            "$GRANFOAM" mesh drum -case "$dest" > "$dest/log.mesh"
            ;;
        sliding)
            cp "$DRUM_CASE/slidingWall/0/U" "$DRUM_CASE/slidingWall/0/p" "$dest/0/"
            rm "$dest/constant/dynamicMeshDict"
            "$GRANFOAM" mesh drum --conformal -case "$dest" > "$dest/log.mesh"
            ;;
        static)
            drum_set "$dest/constant/dynamicMeshDict" omega 0
            # the sliding-wall condition on the wall; the AMI patches stay
            sed -i "/the wall belongs to the rotating crown/d" "$dest/0/U"
            sed -i -E '/^    wall$/,/^    }$/c\    wall\n    {\n        type            rotatingWallVelocity;\n        origin          (0 0 0);\n        axis            (0 0 1);\n        omega           1.21;\n    }' "$dest/0/U"
            grep -q rotatingWallVelocity "$dest/0/U" || { echo "static: wall not replaced" >&2; return 1; }
            "$GRANFOAM" mesh drum -case "$dest" > "$dest/log.mesh"
            ;;
        *)
            echo "drum_make_case: unknown variant '$variant'" >&2
            return 1
            ;;
    esac
    drum_set "$dest/system/controlDict" endTime "$end"
    drum_set "$dest/system/controlDict" writeInterval "$wi"
}

# pimpleFoam's correctPhi on (its default for a moving mesh; the case sets it off)
drum_correct_phi_on() {
    sed -i -E 's|^(    correctPhi[[:space:]]+)no;|\1yes;|' "$1/system/fvSolution"
    grep -qE '^    correctPhi[[:space:]]+yes;' "$1/system/fvSolution"
}

drum_now() { date +%s.%N; }
