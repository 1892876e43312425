#!/usr/bin/env bash
# Create or refresh the project's virtual environment at <repo>/.venv (Python 3.11) with every
# pinned dependency and thor_twin installed editable, then make sure numba's kernel cache is warm
# (every kernel the nodes and the CLI use compiled once: a few minutes on 2 cores the first time,
# a progress line per step). Idempotent: when nothing that decides the environment or the kernels
# changed since the last successful set-up, it only checks and returns (~0.1 s).
#
# Environment: THOR_TWIN_PYTHON (the Python 3.11 to create .venv with), NUMBA_CACHE_DIR (where
# numba keeps compiled kernels; default __pycache__ next to the sources), THOR_TWIN_VENV (use this
# existing environment instead of <repo>/.venv, as it is: nothing is installed into it; thor_twin
# must import from this checkout, e.g. through PYTHONPATH).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
VENV="${THOR_TWIN_VENV:-$ROOT/.venv}"
STAMP="$VENV/.thor_twin_setup"
PY="${THOR_TWIN_PYTHON:-}"

log() { printf '[setup] %s\n' "$*" >&2; }

if [[ -z "$PY" ]]; then
  for cand in python3.11 python3 python; do
    if command -v "$cand" >/dev/null 2>&1 && "$cand" -c 'import sys; sys.exit(sys.version_info[:2] != (3, 11))' 2>/dev/null; then
      PY="$(command -v "$cand")"; break
    fi
  done
fi
if [[ -z "$PY" ]]; then
  log "error: Python 3.11 not found (the ROS 2 Jazzy wheels need it); set THOR_TWIN_PYTHON=/path/to/python3.11"
  exit 2
fi

# Everything that decides the environment's content goes into the stamp.
want="$(cat "$ROOT/requirements.txt" "$ROOT/requirements-ros.txt" "$ROOT/requirements-test.txt" "$ROOT/requirements-nodeps.txt" "$ROOT/constraints.txt" "$ROOT/setup.py" "$ROOT/setup.cfg" | sha256sum | cut -d' ' -f1)"

# numba keys each cached kernel on its source file's path, size and modification time: so does
# the "kernels warm" marker (next to the cache it describes), with the environment's stamp.
kernel_key() {
  { printf '%s\n' "$want"
    grep -rlE --include='*.py' '^\s*@(numba\.)?n?jit' "$ROOT/thor_twin" | LC_ALL=C sort | xargs stat -c '%n %s %Y'
  } | sha256sum | cut -d' ' -f1
}
WARM="${NUMBA_CACHE_DIR:-$ROOT/thor_twin/__pycache__}/.thor_twin_kernels_warm"
warm_kernels() {
  local key; key="$(kernel_key)"
  [[ -f "$WARM" && "$(cat "$WARM")" == "$key" ]] && return 0
  log "compiling the numba kernels of the solver, instrumentation and rating (first run or changed"
  log "kernel sources: a few minutes on 2 cores; later runs load them from the cache)"
  if "$VENV/bin/python" -P -m thor_twin.pipeline_cli warmup --key-file "$WARM" --key "$key"; then
    log "kernels ready"
  else  # never block the tests on it: a broken kernel is for the test suite to name
    log "warning: the kernel warm-up failed (see above); the nodes will compile on their first run"
  fi
}

if [[ -n "${THOR_TWIN_VENV:-}" ]]; then  # someone else's environment: use it, never install into it
  if [[ ! -x "$VENV/bin/python" ]]; then log "error: THOR_TWIN_VENV=$VENV has no bin/python"; exit 2; fi
  warm_kernels
  exit 0
fi

# Fast path (~0.1 s): the stamp matches and the package resolves to this checkout. The full
# import check (rclpy, numba, rosbags: ~1.4 s) runs only after an install.
if [[ -f "$STAMP" && "$(cat "$STAMP")" == "$want" && -x "$VENV/bin/python" ]] \
   && [[ "$("$VENV/bin/python" -P -c 'import thor_twin, os; print(os.path.dirname(os.path.dirname(os.path.realpath(thor_twin.__file__))))' 2>/dev/null)" == "$(realpath "$ROOT")" ]]; then
  warm_kernels
  exit 0
fi

if [[ ! -x "$VENV/bin/python" ]]; then
  log "creating $VENV with $PY"
  "$PY" -m venv "$VENV"
fi
log "installing pinned dependencies (first time: a few minutes)"
"$VENV/bin/python" -m pip install --quiet --disable-pip-version-check pip==26.3
"$VENV/bin/python" -m pip install --quiet --disable-pip-version-check \
  -r "$ROOT/requirements.txt" -r "$ROOT/requirements-test.txt" -c "$ROOT/constraints.txt"
# Test-only packages whose metadata pins conflict with constraints.txt (pyisomme: numpy~=1.26) but
# whose imports work with ours (tested): without their pins (requirements-nodeps.txt says why).
"$VENV/bin/python" -m pip install --quiet --disable-pip-version-check --no-deps -r "$ROOT/requirements-nodeps.txt"
log "installing thor_twin (editable)"
"$VENV/bin/python" -m pip install --quiet --disable-pip-version-check --no-deps --no-build-isolation -e "$ROOT"
"$VENV/bin/python" -c 'import rclpy, numba, rosbags, thor_twin' || { log "error: the environment does not import"; exit 3; }
printf '%s' "$want" > "$STAMP"
log "ready: $VENV"
warm_kernels
