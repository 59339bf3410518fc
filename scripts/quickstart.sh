#!/usr/bin/env bash
# One command for a fresh Debian 12 machine (as root): install the packages, build (Release), run a case
# and leave its plots and ParaView files in out/<case>.
#   bash scripts/quickstart.sh                                # default: the coupled elastic gate (SPH + FE)
#                                                             # -> out/elastic_gate_2d/fe/tip_displacement.png
#   bash scripts/quickstart.sh cases/dambreak_2d/case.yaml    # the 2D dam break of Martin & Moyce
#                                                             # -> out/dambreak_2d/surge_front.png
set -euo pipefail
cd "$(dirname "$0")/.."
case_file=${1:-cases/elastic_gate_2d/case.yaml}
[ -f "$case_file" ] || { echo "quickstart: no case file '$case_file'" >&2; exit 2; }
name=$(basename "$(dirname "$case_file")")
bash scripts/install_dependencies.sh
cmake --preset default
cmake --build --preset default
# `wavestrike run` launches the coupled job (coupler + wavestrike-sph + wavestrike-fe) for a case with a
# `structure:` section and the SPH alone otherwise; --timeout bounds the MPI job.
./build/bin/wavestrike run "$case_file" --out "out/$name" --timeout 1800
if [ -f "out/$name/fe/tip_displacement.png" ]; then
  echo "quickstart: results in out/$name (fe/tip_displacement.png: the gate tip against the experiment;" \
       "sph/particles.xdmf for ParaView)"
else
  echo "quickstart: results in out/$name (summary.json, the PNG plots, particles.xdmf for ParaView)"
fi
