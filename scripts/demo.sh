#!/usr/bin/env bash
# The main demo: set up (idempotent), then go to a location with the shipped checkpoint.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
export MUJOCO_GL="${MUJOCO_GL:-egl}"
.venv/bin/mhc demo --out out/demo "$@"
