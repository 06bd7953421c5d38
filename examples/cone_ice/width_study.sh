#!/usr/bin/env bash
# Sheet-size study of docs/cone.md (issue 15, must-show 4): the default cone scene with open
# boundaries (--inflow; sheet length 2 L_c, L_c = 2.75 m) at sheet widths 3, 5 and 8 L_c
# (8.25, 13.75, 22 m), 10 s records, strength scatter 10 % (the source of randomness), SEEDS seeds
# each, every run checkpointed so that a later session resumes it; then the table.
#
#   width_study.sh BIN OUT [SEEDS] [THREADS]
#   e.g. width_study.sh build/release/bin/cone_ice /work/studies/width 1 2
set -euo pipefail
if [ $# -lt 2 ]; then
  echo "usage: width_study.sh BIN OUT [SEEDS] [THREADS]" >&2
  exit 2
fi
bin=$1 out=$2 seeds=${3:-1} threads=${4:-2}
here=$(cd "$(dirname "$0")" && pwd)
groups=()
for w in 8.25 13.75 22; do
  "$here/seed_runs.sh" "$bin" "$out/w$w" "$seeds" "10" \
    --inflow --sheet-width "$w" --duration 10 --strength-cov 0.1 --threads "$threads"
  groups+=("width_${w}m=$out/w$w/cs10")
done
/usr/bin/python3 "$here/ensemble.py" --csv "$out/width.csv" "${groups[@]}"
