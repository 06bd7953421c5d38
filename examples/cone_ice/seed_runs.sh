#!/usr/bin/env bash
# Resumable seed runs of cone_ice for the convergence studies (docs/cone.md): one process per
# seed and time step, each checkpointed, so that a study longer than a session goes on where it
# stopped when the script is run again (a finished run has its summary.json; an interrupted one
# restarts from its checkpoint). Pool the results with ensemble.py.
#
#   seed_runs.sh BIN OUT SEEDS "CONTACT_STEPS..." [cone_ice options...]
#   e.g. seed_runs.sh build/release/bin/cone_ice /tmp/d067 5 "10 20" \
#          --particle-diameter 0.0666666666666667 --strength-cov 0.1
#   then ensemble.py --csv t.csv "t_c/10=/tmp/d067/cs10" "t_c/20=/tmp/d067/cs20"
set -euo pipefail
if [ $# -lt 4 ]; then
  echo "usage: seed_runs.sh BIN OUT SEEDS \"CONTACT_STEPS...\" [cone_ice options...]" >&2
  exit 2
fi
bin=$1 out=$2 seeds=$3 steps=$4
shift 4
for cs in $steps; do
  for k in $(seq 1 "$seeds"); do
    dir=$out/cs$cs/seed_$k
    [ -f "$dir/summary.json" ] && continue
    mkdir -p "$dir"
    args=(--seed "$k" --contact-steps "$cs" --no-plot --quiet --checkpoint-every 20000
          --out "$dir" "$@")
    [ -f "$dir/checkpoint.ickp" ] && args+=(--restart "$dir/checkpoint.ickp")
    echo "seed_runs.sh: $dir" >&2
    "$bin" "${args[@]}" > "$dir/run.log" 2>&1
  done
done
