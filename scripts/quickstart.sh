#!/usr/bin/env bash
# One command for a fresh Debian 12 machine (as root): install the packages, build (Release), run the
# default case (the 2D dam break of Martin & Moyce) and leave its plots and ParaView files in
# out/dambreak_2d (surge_front.png, history.png, particles.xdmf, summary.json).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_dependencies.sh
cmake --preset default
cmake --build --preset default
./build/bin/wavestrike-sph cases/dambreak_2d/case.yaml --out out/dambreak_2d
echo "quickstart: results in out/dambreak_2d (open particles.xdmf in ParaView; surge_front.png is the plot)"
