#!/usr/bin/env bash
# Shadow factors with confidence intervals (issue 15, must-show 6; docs/multi_leg.md "Ensembles"):
# multi_leg on the open fcc sheet of cone_ice's converged studies (d = 0.1 m, its own-lattice
# calibration, 10 % bond-strength scatter as the source of randomness), each case run for seeds
# 1..SEEDS, one process per run, seed by seed, so that an interrupted study resumes where it
# stopped (a finished run has its summary.json). Pool with shadow_ensemble.py.
#
#   seed_study.sh BIN OUT SEEDS [THREADS] [CASES]
#   e.g. seed_study.sh build/release/bin/multi_leg /work/studies/multi_leg 5 1 "inline_3D"
#   (CASES: inline_3D and/or oblique15_4D; default both)
#   then shadow_ensemble.py --csv docs/multi_leg/ensemble.csv OUT/*
set -euo pipefail
if [ $# -lt 3 ]; then
  echo "usage: seed_study.sh BIN OUT SEEDS [THREADS] [CASES]" >&2
  exit 2
fi
bin=$1 out=$2 seeds=$3 threads=${4:-1} names=${5:-"inline_3D oblique15_4D"}
here=$(cd "$(dirname "$0")" && pwd)
params=$here/../../docs/calibration/cone/fcc_h0.2_d0.1/params.json
common=(--packing fcc --particle-diameter 0.1 --params "$params" --inflow --strength-cov 0.1
        --threads "$threads" --no-plot --quiet)
declare -A cases=(
  [inline_3D]="--layout inline --spacing 3"
  [oblique15_4D]="--layout inline --spacing 4 --drift-angle 15"
)
for k in $(seq 1 "$seeds"); do
  for name in $names; do
    [ -n "${cases[$name]:-}" ] || { echo "seed_study.sh: unknown case $name" >&2; exit 2; }
    dir=$out/$name/seed_$k
    [ -f "$dir/summary.json" ] && continue
    mkdir -p "$dir"
    # shellcheck disable=SC2206
    extra=(${cases[$name]})
    echo "seed_study.sh: $dir" >&2
    "$bin" "${common[@]}" "${extra[@]}" --seed "$k" --out "$dir" > "$dir/run.log" 2>&1
  done
done
