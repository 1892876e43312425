#!/usr/bin/env bash
# Set up the environment (idempotent) and run the whole pytest suite. Extra arguments go to pytest.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$ROOT/launch_scripts/setup.sh"
cd "$ROOT"
# Isolate DDS traffic of the test run: loopback only and a domain id of our own.
export ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST
export ROS_DOMAIN_ID="${ROS_DOMAIN_ID:-$(( (RANDOM % 90) + 10 ))}"
export AMENT_PREFIX_PATH="${THOR_TWIN_VENV:-$ROOT/.venv}${AMENT_PREFIX_PATH:+:$AMENT_PREFIX_PATH}"
exec "${THOR_TWIN_VENV:-$ROOT/.venv}/bin/python" -m pytest -q -p no:cacheprovider "$@"
