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
PY="${THOR_TWIN_VENV:-$ROOT/.venv}/bin/python"
# Fast DDS shared memory of the run's own: DDS processes that earlier runs killed leave locked
# ports in /dev/shm, and a graph that opens one hangs inside DDS, out of every Python timeout's
# reach (a CI run waited 75 min in one). As root with mount namespaces (CI, the dev VM) the
# suite gets an empty /dev/shm of its own; elsewhere the dead participants' files are removed.
if [[ -z "${THOR_TWIN_PRIVATE_SHM:-}" && "$(id -u)" == 0 ]] && unshare -m --propagation private true 2>/dev/null; then
  export THOR_TWIN_PRIVATE_SHM=1
  exec unshare -m --propagation private bash -c \
    'mount -t tmpfs -o mode=1777 thor_twin_shm /dev/shm || echo "[test] no private /dev/shm; using the shared one" >&2
     exec "$@"' bash "$PY" -m pytest -q -p no:cacheprovider "$@"
fi
"$PY" -P -m thor_twin_nodes.fastdds_shm || true
exec "$PY" -m pytest -q -p no:cacheprovider "$@"
