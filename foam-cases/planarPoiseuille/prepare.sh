#!/usr/bin/env bash
# OpenFOAM 1912's pimpleFoam laminar/planarPoiseuille tutorial, prepared as its Allrun does
# for one model: controlDict from controlDict.template (END_TIME), turbulenceProperties from
# turbulenceProperties.template (LAMINAR_MODEL). Usage: prepare.sh CASE_DIR [endTime] [model]
set -euo pipefail
case="${1:?case dir}"
end="${2:-2}"       # the tutorial's test mode; its full run uses 25
model="${3:-Stokes}"
sed "s|END_TIME|$end|g" "$case/system/controlDict.template" > "$case/system/controlDict"
sed "s|LAMINAR_MODEL|$model|g" "$case/constant/turbulenceProperties.template" > "$case/constant/turbulenceProperties"
