#!/usr/bin/env bash
# One-time set-up on a fresh machine: a virtual environment with the project and its dependencies.
# torch is pinned to 2.13.0, the CPU build these machines install from local disk.
set -euo pipefail
cd "$(dirname "$0")/.."
if [ ! -x .venv/bin/python ]; then
  python3 -m venv .venv
fi
.venv/bin/python -m pip install -q --upgrade pip
.venv/bin/python -m pip install -q torch==2.13.0
.venv/bin/python -m pip install -q -e ".[test]"
