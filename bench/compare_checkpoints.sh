#!/usr/bin/env bash
# Two checkpoints measured side by side on one machine (a seeded rollout repeats exactly only on one
# CPU kind, so a new checkpoint is compared with the old one measured again, not with old figures):
# bench/measure_checkpoint.sh on each. Writes OUT/old/... and OUT/new/...; prints one summary line each.
# usage: bash bench/compare_checkpoints.sh OLD.pt NEW.pt OUT
set -euo pipefail
cd "$(dirname "$0")/.."
[ $# -eq 3 ] || { echo "usage: $0 OLD.pt NEW.pt OUT" >&2; exit 2; }
bash bench/measure_checkpoint.sh "$1" "$3/old"
bash bench/measure_checkpoint.sh "$2" "$3/new"
