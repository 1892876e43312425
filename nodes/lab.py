"""Start several thor_twin nodes as separate processes from one interpreter that has imported
what they all need (rclpy, numpy, the pipeline, the node modules) once, then forks one child per
node: each child is a node process of its own (own pid, own rclpy context and DDS participant,
own log file, own exit status), started without paying the ~0.55 s CPU of interpreter start-up
and imports again — on 2 cores, with five nodes starting at once, that was most of the start-up
of run_lab.sh. (The heavy per-node libraries — the solver and numba for dummy_solver, the rating
kernels — are still loaded by the one child that needs them, in parallel.)

    python -m thor_twin_nodes.lab --logs DIR --node NAME [ARGS...] --node NAME [ARGS...] ...

    python -m thor_twin_nodes.lab --args-file PATH   (the same arguments in PATH, see _await_args)

ARGS are the node's command line (``--ros-args --params-file F -p k:=v``). The parent writes
``DIR/pids`` (``NAME PID`` per line) once every child is forked, and ``DIR/NAME.rc`` (the exit
status) when a child ends; it ignores SIGINT / SIGTERM (run_lab.sh signals the nodes themselves)
and exits once every child has ended. ``launch_scripts/run_lab.sh`` uses it unless ros2 is on
PATH (then ``ros2 run`` per node) or ``THOR_TWIN_FORK=0`` (one ``python -m`` per node).
"""
from __future__ import annotations

import importlib
import os
import signal
import sys
import time

from . import fastdds_shm
from ._common import NODE_MODULES, LabNode, note_early_signal, run_child


def parse(argv: list[str]) -> tuple[str, list[tuple[str, list[str]]]]:
    if len(argv) < 2 or argv[0] != "--logs":
        raise SystemExit("usage: python -m thor_twin_nodes.lab --logs DIR --node NAME [ARGS...] ...")
    logs, rest = argv[1], argv[2:]
    nodes: list[tuple[str, list[str]]] = []
    for arg in rest:
        if arg == "--node":
            nodes.append(("", []))
        elif not nodes:
            raise SystemExit(f"thor_twin_nodes.lab: {arg!r} before the first --node")
        elif not nodes[-1][0]:
            if arg not in NODE_MODULES:
                raise SystemExit(f"thor_twin_nodes.lab: unknown node {arg!r} (known: {', '.join(NODE_MODULES)})")
            nodes[-1] = (arg, [])
        else:
            nodes[-1][1].append(arg)
    if not nodes or any(not name for name, _ in nodes):
        raise SystemExit("thor_twin_nodes.lab: --node needs a node name")
    return logs, nodes


class _Interrupted(BaseException):
    def __init__(self, signum: int):
        super().__init__(signum)
        self.signum = signum


def _interrupt(signum, _frame):
    raise _Interrupted(signum)


def _log(text: str) -> None:
    print(f"thor_twin_nodes.lab: {text}", file=sys.stderr, flush=True)


def fork(nodes, classes, logs: str, pids: dict[int, str]) -> None:
    """Fork one node process per (name, args) of ``nodes``; pid -> name into ``pids``."""
    for name, args in nodes:
        sys.stdout.flush()
        sys.stderr.flush()
        signals = {signal.SIGINT, signal.SIGTERM}
        signal.pthread_sigmask(signal.SIG_BLOCK, signals)  # none may reach the child before its handler
        pid = os.fork()
        if pid == 0:  # the node process: a signal before the node's own handlers is kept for them
            for s in signals:
                signal.signal(s, note_early_signal)
            signal.pthread_sigmask(signal.SIG_UNBLOCK, signals)
            run_child(classes[name], [name] + args, os.path.join(logs, f"{name}.log"))  # never returns
        pids[pid] = name
        signal.pthread_sigmask(signal.SIG_UNBLOCK, signals)
    _log(f"forked {', '.join(n for n, _ in nodes)}")


#: s between two looks for the arguments file (``--args-file``): what the nodes wait for
ARGS_POLL_S = 0.005
#: s the launcher waits for its arguments at most (run_lab.sh writes them right after setup.sh,
#: which compiles the kernels first on a cold cache: minutes; run_lab.sh starts a new launcher
#: if this one gave up)
ARGS_TIMEOUT_S = 3600.0


def _await_args(path: str) -> tuple[str, list[tuple[str, list[str]]]]:
    """``--args-file PATH``: run_lab.sh starts this launcher before its own set-up check and the
    test's resolve, so that the imports above overlap them; the node command lines follow in
    PATH (NUL-separated, the usual ``--logs DIR --node NAME ARGS ...``), written once complete
    (renamed into place). Output moves to ``DIR/lab.log`` (with what was printed so far: the
    early log, PATH + ".log"). Gives up when run_lab.sh is gone or after ARGS_TIMEOUT_S."""
    parent, deadline = os.getppid(), time.monotonic() + ARGS_TIMEOUT_S
    waited = time.monotonic()
    while not os.path.exists(path):
        if os.getppid() != parent:
            raise SystemExit("thor_twin_nodes.lab: run_lab.sh is gone; not starting the nodes")
        if time.monotonic() > deadline:
            raise SystemExit(f"thor_twin_nodes.lab: no arguments in {path} within {ARGS_TIMEOUT_S:g} s")
        time.sleep(ARGS_POLL_S)
    with open(path, "rb") as fh:
        argv = [a.decode() for a in fh.read().split(b"\0") if a]
    logs, nodes = parse(argv)
    sys.stdout.flush()
    sys.stderr.flush()
    fd = os.open(os.path.join(logs, "lab.log"), os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o644)
    try:
        with open(path + ".log", "rb") as early:
            os.write(fd, early.read())
    except OSError:
        pass
    os.dup2(fd, 1)
    os.dup2(fd, 2)
    os.close(fd)
    _log(f"arguments after {time.monotonic() - waited:.2f} s of waiting")
    return logs, nodes


def main(argv=None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    args_file = None
    if argv[:1] == ["--args-file"] and len(argv) == 2:
        args_file = argv[1]
    else:
        logs, nodes = parse(argv)
    # Until the pids file lists the nodes, run_lab.sh can only signal this process: a signal
    # then stops the nodes forked so far and the start-up (_Interrupted); afterwards run_lab.sh
    # signals the nodes themselves and this process ignores SIGINT / SIGTERM.
    for s in (signal.SIGINT, signal.SIGTERM):
        signal.signal(s, _interrupt)
    pids: dict[int, str] = {}
    try:
        fastdds_shm.main([])  # dead participants' shared-memory ports would block the new graph
        # What the nodes need is imported once, here, before the fork (numba for the solver,
        # instrumentation and rating too).
        t0 = time.monotonic()
        LabNode.preload()
        _log(f"common imports done in {time.monotonic() - t0:.2f} s (cpu {time.process_time():.2f} s)")
        names = list(NODE_MODULES) if args_file else [name for name, _ in nodes]
        classes = {name: getattr(importlib.import_module(f"thor_twin_nodes.{name}"), NODE_MODULES[name])
                   for name in names}
        for cls in {id(c): c for c in classes.values()}.values():
            if cls.preload is not LabNode.preload:
                cls.preload()
        _log(f"numba and the nodes' libraries ready in {time.monotonic() - t0:.2f} s (cpu {time.process_time():.2f} s)")
        if args_file:
            logs, nodes = _await_args(args_file)
        # All five in one go, after every preload: forking the pulse generator and recorder ~1 s
        # before the other three (to start them earlier) delayed the first test message by ~3 s
        # (measured: run_lab.sh 7.2-8.0 s two-stage vs 4.9-5.8 s one-stage, side by side, quiet
        # machine) -- a late-joining participant's discovery, not the CPU.
        fork(nodes, classes, logs, pids)
        with open(os.path.join(logs, "pids.partial"), "w") as fh:
            fh.write("".join(f"{name} {pid}\n" for pid, name in pids.items()))
        for s in (signal.SIGINT, signal.SIGTERM):
            signal.signal(s, signal.SIG_IGN)
        os.replace(os.path.join(logs, "pids.partial"), os.path.join(logs, "pids"))
    except BaseException as exc:
        for pid in pids:  # no pids file yet: run_lab.sh cannot stop these
            os.kill(pid, signal.SIGTERM)
        for _ in list(pids):
            os.wait()
        if isinstance(exc, _Interrupted):
            _log(f"stopped by {signal.Signals(exc.signum).name} while starting the nodes")
            return 128 + exc.signum
        raise
    while pids:
        pid, status = os.wait()
        name = pids.pop(pid, None)
        if name is None:
            continue
        code = os.waitstatus_to_exitcode(status)
        code = 128 - code if code < 0 else code  # killed by a signal: as a shell reports it
        with open(os.path.join(logs, f"{name}.rc.partial"), "w") as fh:
            fh.write(f"{code}\n")
        os.replace(os.path.join(logs, f"{name}.rc.partial"), os.path.join(logs, f"{name}.rc"))
    return 0


if __name__ == "__main__":
    code = main()
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(code)  # no interpreter teardown (numba, rclpy: 0.5-2 s) after the last node ended
