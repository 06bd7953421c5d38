#!/usr/bin/env bash
# The side-by-side sitting of docs/performance.md: ROUNDS interleaved rounds of the 10^5
# benchmark plate (2000 steps), this library in double and in mixed precision, then LAMMPS from
# ../shared/peers/lammps/run.sh, on 1 and 2 threads / ranks. One line per run on stdout:
#   round R  code  T=threads  ns per particle-step  state hash  bonds broken  peak RSS [MiB]
# (LAMMPS: its loop time over 10^5 x 2000 particle-steps; the line its script reports follows).
#
#   bench/side_by_side.sh BIN_DIR [ROUNDS] [PEERS_DIR]
#   e.g. bench/side_by_side.sh build/release/bin 3 ../shared/peers
set -euo pipefail
if [ $# -lt 1 ]; then
  echo "usage: side_by_side.sh BIN_DIR [ROUNDS] [PEERS_DIR]" >&2
  exit 2
fi
bin=$1 rounds=${2:-3} peers=${3:-$(cd "$(dirname "$0")/../.." && pwd)/shared/peers}
[ -x "$bin/benchmark_plate" ] || { echo "side_by_side.sh: no $bin/benchmark_plate" >&2; exit 2; }
[ -x "$peers/lammps/run.sh" ] || { echo "side_by_side.sh: no $peers/lammps/run.sh" >&2; exit 2; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for r in $(seq 1 "$rounds"); do
  for T in 1 2; do
    for s in double mixed; do
      "$bin/benchmark_plate" --nz 10 --steps 2000 --threads "$T" --scalar "$s" --quiet \
        --out "$work/p" > /dev/null
      /usr/bin/python3 -c "import json,sys; j=json.load(open(sys.argv[1])); print('round $r icedem-$s T=$T', round(j['ns_per_particle_step'], 1), j['state_hash'], j['bonds_broken'], round(j['peak_rss_mib'], 1))" "$work/p/summary.json"
    done
    "$peers/lammps/run.sh" 100k "$T" 2000 > "$work/l.txt" 2>&1
    loop=$(sed -n 's/.*loop_s=\([0-9.]*\).*/\1/p' "$work/l.txt" | tail -1)
    echo "round $r lammps T=$T $(/usr/bin/python3 -c "print(round($loop * 1e9 / (1e5 * 2000), 1))") $(tail -1 "$work/l.txt")"
  done
done
