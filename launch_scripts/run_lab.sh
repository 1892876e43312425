#!/usr/bin/env bash
# The lab's main job: run one test of the matrix through the node graph over DDS.
#
#   launch_scripts/run_lab.sh [TEST]      (default: the matrix's default_test, a spinal VDT test)
#
# Starts pulse_generator, dummy_solver, instrumentation, rating and recorder each as its own
# process (`ros2 run thor_twin NODE` when ros2 is on PATH, else `python -m thor_twin_nodes.NODE`),
# waits for the end of the test, checks the bag and prints `bag: <path>` on a line of its own,
# then the rating summary. Node logs go to <bag>.logs/. SIGINT / SIGTERM stop every node within
# 5 s and leave no complete-looking bag. Exit status: 0 ok, 2 bad input / failed run, 130 / 143
# interrupted.
#
# A node whose part of the test is over but that does not exit (seen: about 1 run in 10, a node
# stuck leaving the DDS graph) never holds the run up: the node process ends itself within ~7 s
# of its work (its exit watchdog: exit status 142, every thread's stack in its log), and once the
# test is closed every node left gets EXIT_BOUND_S more before it is stopped. Either way it is
# named with its last log line ("run_lab: warning: ..."); with the bag complete and checked the
# run still exits 0, else 2.
#
# A node that is still loading (numba compiling its kernels on a cold cache) says so on
# /lab/ready and is waited for; a node that dies is named at once with its last log line, one
# that stops answering within the pulse generator's timeouts (msg_configs/nodes.yaml).
#
# Environment: ROS_DOMAIN_ID (default: one derived from the pid, 100-199),
# ROS_AUTOMATIC_DISCOVERY_RANGE (default LOCALHOST), THOR_TWIN_RUNS_DIR (default bags/runs),
# THOR_TWIN_RUN_TIMEOUT (s, default 120: from the test start to the end of the run; the start
# itself is bounded by the nodes' start_timeout_s / compile_timeout_s), THOR_TWIN_NODE_ARGS
# (extra --ros-args for every node).
set -uo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
if [[ $# -gt 1 ]]; then echo "usage: run_lab.sh [TEST]" >&2; exit 2; fi
VENV="${THOR_TWIN_VENV:-$ROOT/.venv}"
PY="$VENV/bin/python"
ros_env() {  # the environment of every interpreter of the run (needs the venv)
  export AMENT_PREFIX_PATH="${THOR_TWIN_VENV:-$ROOT/.venv}${AMENT_PREFIX_PATH:+:$AMENT_PREFIX_PATH}"
  export ROS_AUTOMATIC_DISCOVERY_RANGE="${ROS_AUTOMATIC_DISCOVERY_RANGE:-LOCALHOST}"
  export ROS_DOMAIN_ID="${ROS_DOMAIN_ID:-$(( 100 + $$ % 100 ))}"
  export PYTHONUNBUFFERED=1
  # one BLAS thread per node: OpenBLAS's worker threads spin-wait after each call, on 2 cores
  # shared by five node processes that is CPU taken from the others (the nodes' arrays are small)
  export OPENBLAS_NUM_THREADS="${OPENBLAS_NUM_THREADS:-1}"
  # The ROS wheels' start-up hook re-executes every interpreter once to set the library path
  # (DESIGN.md section 4): set it here, once, for all seven interpreters of a run.
  if [[ -z "${_ROS_WHEELS_BOOTSTRAP_COMPLETE:-}" ]]; then
    libs="$(dirname "$PY")/../lib"
    for d in "$libs"/python3*/site-packages/ros_*.libs; do [[ -d "$d" ]] && libs="$libs:$(cd "$d" && pwd)"; done
    export LD_LIBRARY_PATH="$libs${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}" _ROS_WHEELS_BOOTSTRAP_COMPLETE=1
  fi
}
TIMEOUT="${THOR_TWIN_RUN_TIMEOUT:-120}"
NODES=(recorder rating instrumentation dummy_solver pulse_generator)

# pause S: wait S seconds without starting a process (a read that times out on a pipe nobody
# writes to): the waiting loops below poll 20-50 times a second, and an external `sleep` plus a
# `grep` per poll cost 0.065 s of CPU per second of run (0.33 s per 100 polls, measured), taken
# from the nodes on these 2 cores
exec {PAUSE_FD}<> <(:)
pause() { read -rt "$1" -u "$PAUSE_FD" _ || true; }

# How the node processes start: `ros2 run thor_twin NODE` each when ros2 is on PATH; else forked
# from one interpreter that imported rclpy, numpy and the node modules once (thor_twin_nodes.lab:
# five separate node processes without five interpreter start-ups); THOR_TWIN_FORK=0: one
# `python -m thor_twin_nodes.NODE` each.
FORK=""
if ! command -v ros2 >/dev/null 2>&1 && [[ "${THOR_TWIN_FORK:-1}" != 0 ]]; then FORK=1; fi
# The forking launcher starts first, with its arguments (which need the test resolved) to follow
# in LAB_ARGS_FILE: its imports (~1.3 s of CPU before any node exists) then overlap setup.sh's
# check and the resolve on the other core. Only when the environment is set up already; should
# setup.sh (re)install it meanwhile (its stamp newer than the launcher), the launcher starts again.
LAUNCHER=""
LAB_ARGS_FILE="${TMPDIR:-/tmp}/thor_twin_lab.$$.$RANDOM"
start_launcher() {
  "$PY" -P -m thor_twin_nodes.lab --args-file "$LAB_ARGS_FILE" >"$LAB_ARGS_FILE.log" 2>&1 &
  LAUNCHER=$!
}
cleanup() {  # on every exit: a launcher still waiting for its arguments, its files
  [[ -n "$LAUNCHER" && ! -f "${LOGS:-/nonexistent}/pids" ]] && kill -TERM "$LAUNCHER" 2>/dev/null
  rm -f -- "$LAB_ARGS_FILE" "$LAB_ARGS_FILE.partial" "$LAB_ARGS_FILE.log"
}
trap cleanup EXIT
STAMP="$VENV/.thor_twin_setup"
if [[ -n "$FORK" && -x "$PY" && ( -n "${THOR_TWIN_VENV:-}" || -f "$STAMP" ) ]]; then
  ros_env
  start_launcher
fi
"$ROOT/launch_scripts/setup.sh" || exit $?
if [[ -z "$LAUNCHER" ]]; then
  ros_env
elif [[ -f "$STAMP" && "$STAMP" -nt "$LAB_ARGS_FILE.log" ]] || ! kill -0 "$LAUNCHER" 2>/dev/null; then
  # set up anew meanwhile, or the launcher gave up waiting (a kernel compile of many minutes)
  kill -TERM "$LAUNCHER" 2>/dev/null; wait "$LAUNCHER" 2>/dev/null; LAUNCHER=""
fi
T0="${EPOCHREALTIME/,/.}"
line="$("$PY" -P -m thor_twin.pipeline_cli resolve "${1:-}")" || exit $?
IFS=$'\t' read -r TEST BAG PARAMS <<<"$line"
LOGS="$BAG.logs"
mkdir -p "$LOGS" || { echo "run_lab: error: cannot create $LOGS" >&2; exit 2; }
# phase marks for the benchmark, without a command substitution: bash loses a trapped SIGINT that
# arrives while it waits for one (`x=$(date)` in a loop: 1 SIGINT of 8 not trapped, measured)
mark() { echo "$1 ${EPOCHREALTIME/,/.}" >>"$LOGS/timing"; }
echo "setup_done $T0" >"$LOGS/timing"
echo "run_lab: test $TEST, domain $ROS_DOMAIN_ID, logs in $LOGS" >&2

declare -A PID=()
LAB_ARGS=()
start_node() {  # NODE [ros args...]
  local node="$1"; shift
  # shellcheck disable=SC2206
  local args=(--ros-args --params-file "$PARAMS" "$@" ${THOR_TWIN_NODE_ARGS:-})
  if [[ -n "$FORK" ]]; then LAB_ARGS+=(--node "$node" "${args[@]}"); return; fi
  local cmd
  if command -v ros2 >/dev/null 2>&1; then cmd=(ros2 run thor_twin "$node"); else cmd=("$PY" -P -m "thor_twin_nodes.$node"); fi
  "${cmd[@]}" "${args[@]}" >"$LOGS/$node.log" 2>&1 &
  PID[$node]=$!
}
start_forked() {  # the launcher forks every node queued by start_node; wait for their pids
  [[ -n "$FORK" ]] || return 0
  [[ -n "$LAUNCHER" ]] || start_launcher
  printf '%s\0' --logs "$LOGS" "${LAB_ARGS[@]}" >"$LAB_ARGS_FILE.partial" && mv -f -- "$LAB_ARGS_FILE.partial" "$LAB_ARGS_FILE"
  while [[ ! -f "$LOGS/pids" ]]; do
    if ! kill -0 "$LAUNCHER" 2>/dev/null; then
      local log="$LOGS/lab.log"; [[ -f "$log" ]] || log="$LAB_ARGS_FILE.log"
      echo "run_lab: error: the node launcher failed:" >&2; tail -5 "$log" >&2
      echo "run_lab: no bag written for $TEST (logs: $LOGS)" >&2
      exit 2
    fi
    pause 0.02
  done
  read_pids
}
node_rc() {  # exit status of a node that has ended (a forked one: as its launcher recorded it)
  local n="$1"
  if [[ -z "$FORK" ]]; then wait "${PID[$n]}"; return $?; fi
  local t=0
  while [[ ! -f "$LOGS/$n.rc" ]] && (( t < 100 )); do
    kill -0 "$LAUNCHER" 2>/dev/null || break
    pause 0.01; t=$(( t + 1 ))
  done
  local rc
  [[ -f "$LOGS/$n.rc" ]] && read -r rc <"$LOGS/$n.rc" && return "$rc"
  return 1
}

read_pids() {  # the forked nodes, once the launcher listed them
  [[ -n "$FORK" && ${#PID[@]} -eq 0 && -f "$LOGS/pids" ]] || return 0
  while read -r node pid; do PID[$node]=$pid; done <"$LOGS/pids"
}
stop_nodes() {  # signal every node still running; KILL what is left after 4 s (all gone within 5 s)
  local sig="$1" t=0
  read_pids
  # a launcher still starting the nodes (no pids file yet) stops those it forked itself
  (( ${#PID[@]} == 0 )) && [[ -n "$LAUNCHER" ]] && kill -"$sig" "$LAUNCHER" 2>/dev/null
  for n in "${!PID[@]}"; do kill -"$sig" "${PID[$n]}" 2>/dev/null; done
  while (( t < 40 )); do
    local alive=0
    if (( ${#PID[@]} == 0 )) && [[ -n "$LAUNCHER" ]]; then
      read_pids  # the list came just after the signal: signal the nodes themselves
      for n in "${!PID[@]}"; do kill -"$sig" "${PID[$n]}" 2>/dev/null; done
      (( ${#PID[@]} == 0 )) && kill -0 "$LAUNCHER" 2>/dev/null && alive=1
    fi
    for n in "${!PID[@]}"; do kill -0 "${PID[$n]}" 2>/dev/null && alive=1; done
    (( alive )) || break
    pause 0.1; t=$(( t + 1 ))
  done
  for n in "${!PID[@]}"; do kill -KILL "${PID[$n]}" 2>/dev/null; done
  [[ -n "$LAUNCHER" ]] && kill -KILL "$LAUNCHER" 2>/dev/null
  wait 2>/dev/null
  # what a killed recorder left: its hidden partial folder (pipeline_cli cleanup does the same)
  rm -rf -- "${BAG%/*}/.${BAG##*/}.partial-"* 2>/dev/null
}

interrupted() {
  echo "run_lab: interrupted ($1); stopping the nodes" >&2
  stop_nodes INT
  echo "run_lab: stopped; no bag written for $TEST" >&2
  exit "$2"
}
trap 'interrupted SIGINT 130' INT
trap 'interrupted SIGTERM 143' TERM

mark resolved
# the shared-memory files of DDS processes that died (killed runs) would block this graph's
# participants: removed first (the forking launcher does it itself, saving an interpreter)
[[ -z "$FORK" ]] && "$PY" -P -m thor_twin_nodes.fastdds_shm
start_node recorder -p "bag_path:=$BAG" -p "summary_path:=$LOGS/summary.txt"
start_node rating
start_node instrumentation
start_node dummy_solver
start_node pulse_generator -p "test:=$TEST"
start_forked
mark nodes_started

last_line() { [[ -s "$LOGS/$1.log" ]] && tail -n 1 "$LOGS/$1.log" || echo "(no output)"; }
report_last_lines() {  # the last log line of every node but $1: where each one stood
  for m in "${NODES[@]}"; do [[ "$m" != "$1" ]] && echo "  $m: $(last_line "$m")" >&2; done
}

# wait for every node; the first failure stops the others. Before the test starts the nodes'
# own handshake bounds the wait (a silent node: start_timeout_s; one reporting that it compiles:
# compile_timeout_s); this outer bound only catches a graph that hangs as a whole.
declare -A RC=()
START_BOUND=1000
# s: how long the nodes still running may take to exit once the test is closed (the pulse
# generator exits after every node reported done) and the recorder checked the bag; each
# node's own exit watchdog (nodes/_common.py, ~7 s) should end a stuck one first
EXIT_BOUND_S=10
EXIT_WATCHDOG=142  # a node process ended by its exit watchdog (128 + SIGALRM)
HUNG=()  # nodes whose work was over but that did not exit by themselves
running=""
deadline=$(( SECONDS + START_BOUND ))
exit_deadline=""
log_before_dump() {  # the node's last log line before its exit watchdog's stack dump
  local line last="(no output)"
  while IFS= read -r line; do
    [[ "$line" == Timeout\ \(* ]] && break
    [[ -n "$line" ]] && last="$line"
  done <"$LOGS/$1.log"
  echo "$last"
}
while (( ${#RC[@]} < ${#PID[@]} )); do
  for n in "${NODES[@]}"; do
    [[ -n "${RC[$n]:-}" ]] && continue
    if ! kill -0 "${PID[$n]}" 2>/dev/null; then
      node_rc "$n"; RC[$n]=$?
      mark "exit_$n"
      if (( RC[$n] == EXIT_WATCHDOG )); then  # its work was over (judged with the bag below)
        echo "run_lab: warning: node $n did not exit after its part of the test; ended by its exit" \
             "watchdog (stack of each thread: $LOGS/$n.log); its last log line: $(log_before_dump "$n")" >&2
        HUNG+=("$n")
        continue
      fi
      if (( RC[$n] != 0 )); then
        echo "run_lab: error: node $n failed (exit ${RC[$n]}):" >&2
        errors="$(grep -E 'ERROR|error:' "$LOGS/$n.log" | tail -5)"
        echo "${errors:-$(last_line "$n")}" >&2
        unset "PID[$n]"
        stop_nodes INT
        report_last_lines "$n"
        echo "run_lab: no bag written for $TEST (logs: $LOGS)" >&2
        exit 2
      fi
    fi
  done
  polls=$(( ${polls:-0} + 1 ))
  if [[ -z "$running" ]] && (( polls % 10 == 0 )) && grep -q '\]: running: ' "$LOGS/pulse_generator.log" 2>/dev/null; then
    running=1; deadline=$(( SECONDS + TIMEOUT ))
  fi
  # the test is closed (every node reported done: the pulse generator exited, or every other
  # node did) and the bag checked: what is left only exits
  if [[ -z "$exit_deadline" && -s "$LOGS/summary.txt" ]] \
     && { [[ "${RC[pulse_generator]:-}" == 0 ]] || (( ${#RC[@]} >= ${#PID[@]} - 1 )); }; then
    exit_deadline=$(( SECONDS + EXIT_BOUND_S ))
  fi
  if [[ -n "$exit_deadline" ]] && (( SECONDS > exit_deadline )); then
    for n in "${NODES[@]}"; do
      [[ -n "${RC[$n]:-}" ]] && continue
      echo "run_lab: warning: node $n did not exit within $EXIT_BOUND_S s of the test's close and the bag check;" \
           "stopping it; its last log line: $(last_line "$n")" >&2
      HUNG+=("$n"); RC[$n]=-1
    done
    stop_nodes INT
    break
  fi
  if (( SECONDS > deadline )); then
    if [[ -n "$running" ]]; then what="within $TIMEOUT s of the test start"; else what="start within $START_BOUND s"; fi
    echo "run_lab: error: the run did not $what (logs: $LOGS)" >&2
    report_last_lines ""
    stop_nodes INT
    exit 2
  fi
  pause 0.05
done
trap - INT TERM
[[ -n "$LAUNCHER" ]] && wait "$LAUNCHER" 2>/dev/null  # (exits with its last node) for the CPU accounting
mark nodes_done

# the recorder read the finished bag back and wrote the summary (a bag that fails the check
# failed the recorder); without it (recorder started by hand) check it here
if [[ -s "$LOGS/summary.txt" ]]; then cat "$LOGS/summary.txt"; else "$PY" -P -m thor_twin.pipeline_cli check "$BAG" || exit $?; fi
mark checked
