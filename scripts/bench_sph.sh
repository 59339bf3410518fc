#!/usr/bin/env bash
# SPH benchmark matrix (issue 2): particle-steps/s, mean neighbours and memory per particle for the 2D
# and 3D dam breaks at about 1e4, 1e5 and (3D) 1e6 particles, on 1 and 2 threads. Each configuration runs
# in its own process (clean peak memory) and reports the fastest of 3 timed runs (the machine is shared).
# Writes a CSV (default bench_sph.csv) and prints a table.
# Usage: scripts/bench_sph.sh [BUILD_DIR] [OUT_CSV]
set -euo pipefail
build=${1:-build}
out=${2:-bench_sph.csv}
bench="$build/bin/wavestrike-sph-bench"
[ -x "$bench" ] || { echo "build first: $bench not found" >&2; exit 2; }
"$bench" --header --dim 2 --particles 1e3 --steps 1 --warmup 0 | head -1 > "$out"
run() {  # dim particles steps
  for t in 1 2; do "$bench" --dim "$1" --particles "$2" --threads "$t" --steps "$3" --warmup 3 >> "$out"; done
}
run 2 1e4 1000
run 2 1e5 100
run 2 1e6 10
run 3 1e4 400
run 3 1e5 40
run 3 1e6 5
/usr/bin/python3 - "$out" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
print(f"{'dim':>3} {'thr':>3} {'particles':>10} {'fluid':>9} {'p-steps/s':>11} {'/core':>10} {'fluid-steps/s':>13} {'speedup':>7} {'neigh':>6} {'B/p solver':>10} {'B/p peak':>9}")
base = {}
for r in rows:
    key = (r['dim'], r['particles'])
    ps = float(r['particle_steps_per_s'])
    if r['threads'] == '1':
        base[key] = ps
    sp = ps / base.get(key, ps)
    print(f"{r['dim']:>3} {r['threads']:>3} {float(r['particles']):>10.0f} {int(r['fluid']):>9} {ps:>11.3g} {ps/int(r['threads']):>10.3g} {float(r['fluid_steps_per_s']):>13.3g} {sp:>7.2f} {float(r['mean_neighbours']):>6.1f} {float(r['solver_bytes_per_particle']):>10.0f} {float(r['peak_rss_bytes_per_particle']):>9.0f}")
PY
