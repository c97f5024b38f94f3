#!/usr/bin/env bash
# Merges the shard summaries of a Slurm (or any) sharded batch into DIR/summary.csv, in problem
# order, byte-identical to an unsharded run. Usage: merge.sh DIR [DIR...]
set -euo pipefail
bin=${FIVEBAR_PLAN:-fivebar-plan}
exec "$bin" --merge "$@"
