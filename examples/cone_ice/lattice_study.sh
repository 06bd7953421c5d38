#!/usr/bin/env bash
# Resolution study on the sheet's own lattice (docs/cone.md, issue 15 must-show 3): an fcc sheet
# (cubic: its compression block loaded along z is the sheet loaded along x; no straight contact
# chain along any cube axis) with the fcc calibration of each particle size
# (docs/calibration/cone/fcc_h0.2_d<d>/params.json, picked by cone_ice itself), at a fixed width
# of 3 L_c (8.25 m, L_c = 2.75 m) with open boundaries (--inflow), 10 s records, strength scatter
# 10 % (as calibrated), SEEDS seeds per size, each run checkpointed so that a later session
# resumes it; then the table.
#
#   lattice_study.sh BIN OUT [SEEDS] [THREADS] [DIAMETERS]
#   e.g. lattice_study.sh build/release/bin/cone_ice /work/studies/lattice 3 1 "0.1 0.0666666666666667"
set -euo pipefail
if [ $# -lt 2 ]; then
  echo "usage: lattice_study.sh BIN OUT [SEEDS] [THREADS] [DIAMETERS]" >&2
  exit 2
fi
bin=$1 out=$2 seeds=${3:-1} threads=${4:-2} diameters=${5:-"0.1 0.0666666666666667 0.05"}
here=$(cd "$(dirname "$0")" && pwd)
groups=()
for d in $diameters; do
  tag=d$(printf '%.3g' "$d")
  "$here/seed_runs.sh" "$bin" "$out/$tag" "$seeds" "10" \
    --packing fcc --particle-diameter "$d" --inflow --sheet-width 8.25 --duration 10 \
    --strength-cov 0.1 --threads "$threads"
  groups+=("fcc_$tag=$out/$tag/cs10")
done
/usr/bin/python3 "$here/ensemble.py" --csv "$out/lattice.csv" "${groups[@]}"
