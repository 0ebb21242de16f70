#!/usr/bin/env bash
# Set up a fresh Debian 12 machine and run the main job:
#   bash scripts/main-job.sh [sph run arguments...]
# Installs the Debian packages, builds, then runs `sph run` on the built-in default footpad
# impact (GPU engine if usable, else the CPU engine), or on the arguments given.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake --preset default
cmake --build --preset default -j "$(nproc)"
exec ./build/app/sph run "$@"
