#!/usr/bin/env bash
# Replay the sled channel of a recorded test through the twin and rate the twin against the
# recorded channels (of BAG itself by default, or of REFERENCE):
#
#   launch_scripts/replay.sh BAG [--against REFERENCE] [--metric iso18571|cora] [--json] [--min-score X]
#
# Prints the rating summary (the total and per channel) and the injury criteria of the replay.
# Exit status: 0 ok, 1 below --min-score, 2 bad input (missing, corrupt or truncated bag ...).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$ROOT/launch_scripts/setup.sh"
if [[ $# -lt 1 ]]; then echo "usage: replay.sh BAG [--against REFERENCE] [--metric M] [--json]" >&2; exit 2; fi
exec "${THOR_TWIN_VENV:-$ROOT/.venv}/bin/python" -m thor_twin replay "$@"
