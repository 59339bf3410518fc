#!/bin/bash
# Strong scaling of the decomposed SPH (docs/notes/issue-15.md, session 4): the 3D dam break at ~1e5 fluid
# particles (cases/dambreak_3d with particle_spacing 0.0093), 1 process x 1 thread against 2 ranks x 1
# thread, each for 0 and STEPS steps (the difference is the steps' cost). Prints the load, wall and CPU
# (user, sys) of every run and each rank's figures from summary.json.
# Usage: scripts/scale_sph_ranks.sh [BIN=build/bin/wavestrike-sph] [STEPS=30] [OUT=/tmp/scale_sph_ranks]
set -u
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMP_WAIT_POLICY=PASSIVE
B=${1:-build/bin/wavestrike-sph}; S=${2:-30}; O=${3:-/tmp/scale_sph_ranks}
mkdir -p "$O"
C=$O/dambreak_3d_1e5.yaml
sed 's/particle_spacing: 0.02/particle_spacing: 0.0093/; s/^name: dambreak_3d/name: dambreak_3d_1e5/' \
  "$(dirname "$0")/../cases/dambreak_3d/case.yaml" > "$C"
for rep in 1 2; do
  for steps in 0 "$S"; do
    uptime
    /usr/bin/time -f "1 process, $steps steps: wall %e s, user %U s, sys %S s" env OMP_NUM_THREADS=1 \
      "$B" "$C" --out "$O/p_$steps" --threads 1 --max-steps "$steps" --no-plots 2>&1 | grep "1 process"
    /usr/bin/time -f "2 ranks, $steps steps: wall %e s, user %U s, sys %S s" timeout 500 mpirun --oversubscribe \
      --timeout 480 --mca mpi_yield_when_idle 1 -np 2 env OMP_NUM_THREADS=1 "$B" "$C" --out "$O/r2_$steps" \
      --threads 1 --max-steps "$steps" --no-plots 2>&1 | grep "2 ranks"
    /usr/bin/python3 - "$O" "$steps" <<'PY'
import json, sys
o, steps = sys.argv[1], sys.argv[2]
print("  1 process summary wall_s", round(json.load(open(f"{o}/p_{steps}/summary.json"))["wall_s"], 3))
for p in json.load(open(f"{o}/r2_{steps}/summary.json"))["decomposition"]["per_rank"]:
    print("  rank", p["rank"], {k: round(v, 3) if isinstance(v, float) else v for k, v in p.items() if k != "rank"})
PY
  done
done
