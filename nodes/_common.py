"""What every thor_twin node shares: start-up with parameters from msg_configs/nodes.yaml, QoS
from msg_configs/qos.yaml, the test documents (/test/spec, /test/metadata, /test/status), the
ready handshake (/lab/ready), output gating until every announced subscriber is matched, clean
shutdown on SIGINT / SIGTERM / end of test, and the exit status.

Errors a user or the transport can cause are :mod:`thor_twin.errors` types; a node that meets
one logs it, tells the graph (``/test/status`` aborted where it owns it), and exits non-zero.
"""
from __future__ import annotations

import faulthandler
import importlib
import os
import signal
import sys
import threading
import time
import traceback
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

import rclpy
from rclpy.clock import Clock, ClockType
from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor
from rclpy.context import Context
from rclpy.exceptions import InvalidParameterTypeException, InvalidParameterValueException
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from rclpy.signals import SignalHandlerOptions
from rclpy.task import Future
from std_msgs.msg import String

from thor_twin import pipeline
from thor_twin.io import bag as bagio
from thor_twin.errors import ConfigError, ThorTwinError, TransportError
from thor_twin.paths import config_file

EXIT_ERROR = 2
EXIT_SIGNAL = {signal.SIGINT: 130, signal.SIGTERM: 143}
# s: how often spin checks for a signal, a finished node and the close of the test. Every timer
# tick is a Python callback in each of the five nodes, all the run long: at 100 Hz per timer the
# nodes' timers took ~1500 callbacks/s (0.03-0.05 ms each) of the 2 cores, more the longer a
# loaded machine stretches the run
CHECK_PERIOD_S = 0.02
# A node busy before it can be ready (numba compiling the solver kernels on a cold cache: minutes
# on 2 cores) says so on /lab/ready every HEARTBEAT_S; the pulse generator waits for such a node
# up to its compile_timeout_s, and takes it for stuck once no heartbeat came for HEARTBEAT_LAPSE_S.
HEARTBEAT_S = 1.0
#: the most a node process waits for its DDS teardown before it exits anyway (_bounded_teardown)
TEARDOWN_S = 3.0
#: s beyond TEARDOWN_S after which a node process whose work is over is ended by the kernel
#: (arm_exit_watchdog: SIGALRM, exit status 142), with every thread's stack in its log
EXIT_WATCHDOG_MARGIN_S = 1.5
#: the exit status of a node process ended by its exit watchdog (128 + SIGALRM, as a shell says)
EXIT_WATCHDOG = 128 + signal.SIGALRM
HEARTBEAT_LAPSE_S = 15.0
BLOCKED_GAP_S = 1.0  # a gap between two start checks this long: the checker itself was blocked


def message_class(msgtype: str):
    """The rclpy message class of ``pkg/msg/Name``."""
    pkg, _, name = msgtype.split("/")
    return getattr(importlib.import_module(f"{pkg}.msg"), name)


def qos_profile(spec: pipeline.QosSpec) -> QoSProfile:
    return QoSProfile(
        history=HistoryPolicy.KEEP_ALL if spec.history == "keep_all" else HistoryPolicy.KEEP_LAST,
        depth=spec.depth,
        reliability=ReliabilityPolicy.RELIABLE if spec.reliability == "reliable" else ReliabilityPolicy.BEST_EFFORT,
        durability=(DurabilityPolicy.TRANSIENT_LOCAL if spec.durability == "transient_local"
                    else DurabilityPolicy.VOLATILE))


@dataclass(frozen=True)
class Param:
    """A node parameter: its default (the one source of it: msg_configs/nodes.yaml states the
    same values, tests/test_nodes.py checks that they agree), what it means and, for numbers,
    its allowed range (rclpy rejects a value outside it when the node starts)."""

    default: object
    description: str
    range: tuple | None = None

    def descriptor(self, name: str) -> ParameterDescriptor:
        desc = ParameterDescriptor(name=name, description=self.description)
        if self.range is not None:
            lo, hi = self.range
            if isinstance(self.default, bool) or not isinstance(self.default, (int, float)):
                raise TypeError(f"parameter {name}: a range needs a numeric default")
            if isinstance(self.default, int):
                desc.integer_range = [IntegerRange(from_value=int(lo), to_value=int(hi), step=0)]
            else:
                desc.floating_point_range = [FloatingPointRange(from_value=float(lo), to_value=float(hi), step=0.0)]
        return desc


#: parameters every node declares
COMMON_PARAMS = {
    "start_timeout_s": Param(60.0, "s: waiting for the graph before the test (a node that never "
                             "answers, a publisher without its subscribers)", (1.0, 3600.0)),
    "end_timeout_s": Param(20.0, "s: waiting for missing samples after the test end, then a "
                           "TransportError names the topic and the first missing sample", (1.0, 3600.0)),
    "compile_timeout_s": Param(900.0, "s: waiting for a node that reports it is alive and loading "
                               "(numba compiling its kernels on a cold cache)", (1.0, 7200.0)),
}


def numba_ready() -> None:
    """Import numba and initialise its CPU target (the registries and BLAS bindings that its
    first kernel load would set up: ~0.4 s CPU per process), for LabNode.preload of the nodes
    that run kernels."""
    from numba.core.registry import cpu_target

    cpu_target.target_context.refresh()


class Stop(BaseException):
    """Raised in the spin loop when a signal asks the node to stop — or straight from the
    signal handler while the node is blocked in long start-up work (``LabNode.starting``). A
    BaseException, like KeyboardInterrupt, so that no callback guard takes it for a failure."""

    def __init__(self, signum: int):
        super().__init__(signal.Signals(signum).name)
        self.signum = signum


class LabNode(Node):
    """Base of the five nodes. Subclasses declare their parameters, create their endpoints and
    set ``self.finished`` (and ``self.exit_code``) when their part of the test is done."""

    #: topics this node subscribes to (announced on /lab/ready so that publishers can wait)
    subscribes: tuple[str, ...] = ()
    #: this node's own parameters (COMMON_PARAMS are added)
    PARAMS: dict[str, Param] = {}
    #: the node that owns the test status (running / end / closed); any node may abort it
    owns_status = False

    def __init__(self, name: str, context: Context | None = None, **kwargs):
        super().__init__(name, context=context, **kwargs)
        self.qos = pipeline.load_qos_config()
        self.steady = Clock(clock_type=ClockType.STEADY_TIME)
        self.params = self._declare_params({**COMMON_PARAMS, **self.PARAMS})
        self.start_timeout_s = self.params["start_timeout_s"]
        self.end_timeout_s = self.params["end_timeout_s"]
        self.compile_timeout_s = self.params["compile_timeout_s"]
        self.close_grace_s = 2.0
        self.exit_watchdog = False  # set by _run for a node that is its process (not in-process tests)
        self._done_at = None
        self._done_reported = False
        self.finished = False
        self.exit_code = 0
        self.error: BaseException | None = None
        self.spec: dict | None = None
        self.meta: dict | None = None
        self.status: dict = {}
        self.ready_docs: dict[str, dict] = {}
        self.end_wall: float | None = None
        self.started_wall = time.monotonic()
        self.running_wall: float | None = None  # when the test started (status running)
        self._last_start_check: float | None = None
        self._blocked_s = 0.0
        self._announced = False
        self.busy = False  # inside starting(): long work in a callback
        self.stop_signal: int | None = None  # set by the signal handler of run()
        self.aborted_by = None
        self._gated: dict[str, object] = {}  # topic -> publisher waiting for its subscribers
        self._ready_pub = self.create_publisher(String, pipeline.READY, self.qos_for(pipeline.READY))
        # heartbeats of a node still loading go on a topic of their own: on /lab/ready (keep
        # last 32 for all writers) a flood of them pushed other nodes' ready out of a reader
        # whose executor was blocked meanwhile
        self._heartbeat_pub = self.create_publisher(String, pipeline.HEARTBEAT, self.qos_for(pipeline.HEARTBEAT))
        self.heartbeats: dict[str, dict] = {}
        self._status_pub = self.create_publisher(String, pipeline.STATUS, self.qos_for(pipeline.STATUS))
        self._progress_pub = self.create_publisher(String, pipeline.PROGRESS, self.qos_for(pipeline.PROGRESS))
        self.progress_docs: dict[str, dict] = {}
        self._progress: int | None = None  # samples of every input topic last reported
        self.wait_for: list[str] = []  # nodes that must be ready before the test (pulse generator)
        self._subs = [self.create_subscription(String, pipeline.READY, self.guard(self._on_ready),
                                               self.qos_for(pipeline.READY)),
                      self.create_subscription(String, pipeline.PROGRESS, self.guard(self._on_progress),
                                               self.qos_for(pipeline.PROGRESS)),
                      self.create_subscription(String, pipeline.HEARTBEAT, self.guard(self._on_heartbeat),
                                               self.qos_for(pipeline.HEARTBEAT))]

    @staticmethod
    def preload() -> None:
        """Import (and initialise) what this node will need, without touching DDS: the forking
        launcher (thor_twin_nodes.lab) calls it for every node before it forks them, so that the
        five node processes share the work instead of each doing it again (a node started on its
        own does the same work where it needs it). Kernels are not loaded here: that stays in the
        node, inside ``starting()`` (heartbeats while numba compiles on a cold cache)."""
        import rclpy.experimental  # noqa: F401 - the EventsExecutor of _run

        ts = bagio.typestore()  # rosbags' typestores: every codec builds its template with it
        # rosbags generates and compiles a (de)serialiser per message type on its first use
        for msgtype in set(stream_topics().values()):
            ts.deserialize_cdr(ts.serialize_cdr(bagio.default_message(msgtype), msgtype), msgtype)

    def _declare_params(self, table: dict[str, Param]) -> dict:
        """Declare every parameter of ``table`` with its descriptor; name -> value. A value of
        the wrong type or outside its range is a ConfigError naming the parameter."""
        values = {}
        for name, spec in table.items():
            try:
                values[name] = self.declare_parameter(name, spec.default, spec.descriptor(name)).value
            except (InvalidParameterValueException, InvalidParameterTypeException) as exc:
                raise ConfigError(f"{self.get_name()}: parameter {name}: {exc}") from None
        return values

    # -- endpoints ------------------------------------------------------------------------------

    def qos_for(self, topic: str) -> QoSProfile:
        return qos_profile(self.qos.for_topic(topic))

    def publisher(self, msgtype, topic: str):
        cls = message_class(msgtype) if isinstance(msgtype, str) else msgtype
        return self.create_publisher(cls, topic, self.qos_for(topic))

    def subscribe(self, msgtype, topic: str, callback, raw: bool = False, after_done: bool = False,
                  guarded: bool = True):
        """A subscription with this topic's QoS; the callback runs under ``guard`` unless
        ``guarded`` is False (a callback that cannot fail, e.g. StreamBuffers.appender)."""
        cls = message_class(msgtype) if isinstance(msgtype, str) else msgtype
        sub = self.create_subscription(cls, topic, self.guard(callback, after_done) if guarded else callback,
                                       self.qos_for(topic), raw=raw)
        self._subs.append(sub)
        return sub

    def follow_test(self, spec=True, metadata=True, status=True) -> None:
        """Subscribe to the test documents (latched); subclasses override on_spec/on_metadata/on_status."""
        if spec:
            self.subscribe(String, pipeline.SPEC, self._on_spec)
        if metadata:
            self.subscribe(String, pipeline.METADATA, self._on_metadata)
        if status:
            self.subscribe(String, pipeline.STATUS, self._on_status, after_done=True)

    def guard(self, fn, after_done: bool = False):
        """Wrap a callback: an error ends the node with a clear message instead of a traceback.
        Once the node reported done only ``after_done`` callbacks (test status) still run."""
        def wrapped(*args):
            if self.finished or (self._done_at is not None and not after_done):
                return None
            try:
                return fn(*args)
            except Exception as exc:  # noqa: BLE001 - reported, then the node exits non-zero
                self.fail(exc)
                return None
        return wrapped

    def every(self, period_s: float, fn):
        """A timer on the steady clock (sim time does not run before the test starts)."""
        return self.create_timer(period_s, self.guard(fn), clock=self.steady)

    # -- test documents -------------------------------------------------------------------------

    def _on_spec(self, msg):
        doc = pipeline.loads(msg.data, pipeline.SPEC)
        if self.spec is None:
            self.spec = doc
            self.on_spec(doc)

    def _on_metadata(self, msg):
        doc = pipeline.loads(msg.data, pipeline.METADATA)
        if self.meta is None:
            self.meta = doc
            self.on_metadata(doc)

    def _on_status(self, msg):
        doc = pipeline.loads(msg.data, pipeline.STATUS)
        if self.status.get("state") == "closed":
            return
        self.status = doc
        state = doc.get("state")
        if state == "running" and self.running_wall is None:
            self.running_wall = time.monotonic()
        if state == "end" and self.end_wall is None:
            self.end_wall = time.monotonic()
        if state == "aborted" and doc.get("node") != self.get_name():
            self.aborted_by = doc.get("node")
            raise TransportError(f"test aborted by {doc.get('node', '?')}: {doc.get('reason', '')}")
        self.on_status(doc)

    def publish_status(self, state: str, **extra) -> None:
        """Tell the graph (latched /test/status): running / end from the pulse generator,
        aborted from any node that fails, so that every other node stops too."""
        doc = {"state": state, "node": self.get_name(), **extra}
        if self.owns_status or state == "aborted":
            self._status_pub.publish(String(data=pipeline.dumps(doc)))

    def on_spec(self, doc: dict) -> None:
        pass

    def on_metadata(self, doc: dict) -> None:
        pass

    def on_status(self, doc: dict) -> None:
        pass

    # -- ready handshake and output gating -------------------------------------------------------

    def announce_ready(self, **extra) -> None:
        doc = {"node": self.get_name(), "pid": os.getpid(), "state": "ready",
               "subscribes": list(self.subscribes), **extra}
        self._ready_pub.publish(String(data=pipeline.dumps(doc)))
        self._announced = True

    @contextmanager
    def starting(self, what: str):
        """Long work before this node can be ready (loading or compiling numba kernels): logs
        what it is, and a heartbeat thread tells the graph 'alive, <what>' on /lab/heartbeat
        every HEARTBEAT_S while the executor is blocked in it, so that the pulse generator waits
        instead of giving up on a node that is merely compiling."""
        if self.stop_signal is not None:  # a signal came in before this work began
            raise Stop(self.stop_signal)
        self.get_logger().info(f"{what} (compiling them takes minutes when the numba cache is cold)")
        t0 = time.monotonic()
        stop = threading.Event()

        def beat():
            while True:
                doc = {"node": self.get_name(), "pid": os.getpid(), "state": "starting", "what": what,
                       "elapsed_s": round(time.monotonic() - t0, 1), "subscribes": list(self.subscribes)}
                self._heartbeat_pub.publish(String(data=pipeline.dumps(doc)))
                if stop.wait(HEARTBEAT_S):
                    return

        thread = threading.Thread(target=beat, name=f"{self.get_name()}-heartbeat", daemon=True)
        thread.start()
        self.busy = True  # a signal now interrupts the work itself (see run)
        try:
            yield
        finally:
            self.busy = False
            stop.set()
            thread.join()
        self.get_logger().info(f"{what}: done in {time.monotonic() - t0:.1f} s")

    def _on_ready(self, msg):
        doc = pipeline.loads(msg.data, pipeline.READY)
        self.ready_docs[str(doc.get("node"))] = doc

    def _on_heartbeat(self, msg):
        doc = pipeline.loads(msg.data, pipeline.HEARTBEAT)
        doc["received"] = time.monotonic()
        self.heartbeats[str(doc.get("node"))] = doc

    def is_ready(self, node: str) -> bool:
        return node in self.ready_docs

    def report_progress(self, count: int) -> None:
        """Tell the pulse generator how many samples of every channel topic arrived (its flow
        control keeps the sled at most a few blocks ahead of the slowest consumer)."""
        if count != self._progress:
            self._progress = count
            self._progress_pub.publish(String(data=pipeline.dumps({"node": self.get_name(), "samples": count})))

    def _on_progress(self, msg):
        doc = pipeline.loads(msg.data, pipeline.PROGRESS)
        self.progress_docs[str(doc.get("node"))] = doc
        self.on_progress(doc)

    def on_progress(self, doc: dict) -> None:
        pass

    def delivered(self, publishers: dict, n: int) -> bool:
        """True when every announced subscriber node of each publisher's topic (topic -> pub)
        has reported all ``n`` samples of its input (progress) or that it is done. (Waiting for
        DDS acknowledgements instead stalls for seconds once a reader has exited.)"""
        me = self.get_name()
        for topic in publishers:
            for node, doc in self.ready_docs.items():
                if node == me or topic not in doc.get("subscribes", ()):
                    continue
                prog = self.progress_docs.get(node, {})
                if not (prog.get("done") or int(prog.get("samples") or 0) >= n):
                    return False
        return True

    def all_done(self, nodes) -> bool:
        return all(self.progress_docs.get(n, {}).get("done") for n in nodes)

    def subscribers_expected(self, topic: str) -> int:
        return sum(1 for d in self.ready_docs.values() if topic in d.get("subscribes", ()))

    def matched(self, publishers: dict, nodes=()) -> bool:
        """True when every node of ``nodes`` announced itself and each publisher (topic -> pub)
        is matched with every announced subscriber of its topic."""
        self._gated = publishers
        if not all(self.is_ready(n) for n in nodes):
            return False
        return all(pub.get_subscription_count() >= self.subscribers_expected(topic)
                   for topic, pub in publishers.items())

    def check_start_timeout(self, what: str) -> None:
        """TransportError once ``what`` is not reached: after ``start_timeout_s`` (counted from
        this node's start, or from the test start for what happens after it) for a node that
        never answered or a publisher still unmatched; a node that reports 'alive, starting'
        (heartbeats) is waited for up to ``compile_timeout_s``, and is taken for stuck as soon as
        its heartbeats stop for HEARTBEAT_LAPSE_S."""
        now = time.monotonic()
        # time this node itself could not check (its executor blocked in a long callback, e.g.
        # another node of the same process loading kernels) is not the others' delay
        last, self._last_start_check = self._last_start_check, now
        if last is not None and now - last > BLOCKED_GAP_S:
            self._blocked_s += now - last
            return  # let what queued up meanwhile (ready docs, heartbeats) be read first
        wanted = self.status.get("nodes") or self.wait_for
        missing = [n for n in wanted if not self.is_ready(n)]
        busy = {n: self.heartbeats[n] for n in missing if n in self.heartbeats}
        lapsed = [n for n, d in busy.items() if now - d["received"] > HEARTBEAT_LAPSE_S]
        if lapsed:
            raise TransportError(f"{self.get_name()}: {what} not reached: "
                                 + ", ".join(f"{n} stopped answering {now - busy[n]['received']:.0f} s ago while "
                                             f"{busy[n].get('what', 'starting')}" for n in lapsed))
        waited = now - max(self.started_wall, self.running_wall or 0.0) - self._blocked_s
        silent = [n for n in missing if n not in busy]
        limit = self.start_timeout_s if silent or not busy else max(self.start_timeout_s, self.compile_timeout_s)
        if waited > limit:
            unmatched = [t for t, pub in self._gated.items() if pub.get_subscription_count() < self.subscribers_expected(t)]
            raise TransportError(f"{self.get_name()}: {what} not reached within {limit:g} s"
                                 + (f" (no ready from {', '.join(silent)})" if silent else "")
                                 + "".join(f" ({n} alive but still {d.get('what', 'starting')} after "
                                           f"{d.get('elapsed_s', 0):.0f} s)" for n, d in busy.items())
                                 + (f" (subscribers not matched on {', '.join(unmatched)})" if unmatched else ""))

    def check_end_timeout(self, checks, what: str = "") -> None:
        """After the end of the test, TransportError naming the first incomplete topic once
        ``end_timeout_s`` has passed."""
        if self.end_wall is not None and time.monotonic() - self.end_wall > self.end_timeout_s:
            for check in checks:
                check.require_complete()
            raise TransportError(f"{self.get_name()}: not finished {self.end_timeout_s:g} s after the test end"
                                 + (f" ({what})" if what else ""))

    # -- ending ---------------------------------------------------------------------------------

    def finish(self, code: int = 0) -> None:
        """End this node's part of the test. On success it reports done (the producers and
        the pulse generator wait for that) and exits when the pulse generator closes the test
        (status ``closed``, sent once every node is done) or after ``close_grace_s``. DDS
        acknowledgements are not awaited: they lag by up to a heartbeat period (seconds)."""
        if code != 0:
            self.exit_code = code
            self.finished = True
            return
        if self._done_at is None:
            self._done_at = time.monotonic()
            self.report_done()
            if self.exit_watchdog:  # from here to the end of the process: bounded
                arm_exit_watchdog(self.close_grace_s + 2 * CHECK_PERIOD_S + TEARDOWN_S + EXIT_WATCHDOG_MARGIN_S)

    def report_done(self) -> None:
        """Tell the graph that this node's part is done (the producers and the pulse generator
        wait for that), once; ``finish`` does it too. A node with work of its own left, which no
        other node waits for (the recorder reading its closed bag back), calls it first, and the
        others close the test and exit meanwhile."""
        if not self._done_reported:
            self._done_reported = True
            self._progress_pub.publish(String(data=pipeline.dumps(
                {"node": self.get_name(), "samples": self._progress, "done": True})))

    def _closing(self):
        if self._done_at is None or self.finished:
            return
        if self.status.get("state") == "closed" or time.monotonic() - self._done_at > self.close_grace_s:
            self.exit_code = 0
            self.finished = True

    def fail(self, exc: BaseException) -> None:
        self.error = exc
        if isinstance(exc, ThorTwinError):
            self.get_logger().error(f"{type(exc).__name__}: {exc}")
            code = exc.exit_code
        else:
            self.get_logger().error("internal error:\n" + "".join(traceback.format_exception(exc)))
            code = 1
        self.stop(str(exc))
        self.finish(code)

    def stop(self, reason: str) -> None:
        """Undo partial work and tell the others; never raises."""
        try:
            self.abort(reason)
            if self.aborted_by is None:  # the first to fail tells the others
                self.publish_status("aborted", reason=reason)
        except Exception as inner:  # noqa: BLE001 - still exit with the first error
            self.get_logger().error(f"while aborting: {inner}")

    def abort(self, reason: str) -> None:
        """Undo partial work (the recorder removes its unfinished bag). Called once on error or signal."""


def with_default_params(argv: list[str]) -> list[str]:
    """argv with ``--ros-args --params-file msg_configs/nodes.yaml`` unless a params file is given."""
    if "--params-file" in argv:
        for i, a in enumerate(argv):
            if a == "--params-file":
                if i + 1 >= len(argv) or not Path(argv[i + 1]).is_file():
                    raise ConfigError(f"parameter file missing: {argv[i + 1] if i + 1 < len(argv) else '(none)'}")
        return argv
    params = str(config_file("nodes.yaml"))
    if "--ros-args" in argv:
        i = argv.index("--ros-args")
        return argv[:i + 1] + ["--params-file", params] + argv[i + 1:]
    return argv + ["--ros-args", "--params-file", params]


def run(node_cls, args=None) -> int:
    """Run one node in its own context until its part of the test is done or a signal stops it.
    Returns the exit status (0 done, 2 thor_twin error, 130 SIGINT, 143 SIGTERM). Run as the
    program (``args`` None: ``python -m``, ``ros2 run``), it ends the process with that status
    once the node is shut down cleanly, skipping the interpreter's teardown (0.5-2 s of module
    finalisation with numba, scipy and rclpy loaded, on every node of every run)."""
    code = _run(node_cls, args, own_process=args is None)
    if args is None:
        _exit_process(node_cls.node_name, code)
    return code


def arm_exit_watchdog(limit_s: float) -> None:
    """End this process within ``limit_s`` whatever it is stuck in, with every thread's Python
    stack in its log first: for a node process whose work is over (reported done, failed or
    stopped), which only has to leave the DDS graph and exit. Neither part needs the GIL, so a
    thread blocked in DDS while holding it (where a Python watchdog thread would wait too)
    cannot stop them: faulthandler's C thread writes the stacks at ``limit_s``, and the kernel
    ends the process on SIGALRM (default action) EXIT_WATCHDOG_MARGIN_S later -- exit status
    EXIT_WATCHDOG (142), which run_lab.sh names. Calling it again re-arms it."""
    faulthandler.dump_traceback_later(limit_s, exit=False, file=sys.stderr)
    signal.signal(signal.SIGALRM, signal.SIG_DFL)
    signal.setitimer(signal.ITIMER_REAL, limit_s + 0.5)


def _exit_process(name: str, code: int):
    """End this node process now, after a line with its CPU time (the benchmark's figure)."""
    import resource

    use = resource.getrusage(resource.RUSAGE_SELF)
    print(f"{name}: exit {code}, cpu {use.ru_utime:.2f} s user {use.ru_stime:.2f} s system", file=sys.stderr)
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(code)


#: node name -> class name in thor_twin_nodes.<name>
NODE_MODULES = {"pulse_generator": "PulseGenerator", "dummy_solver": "DummySolver",
                "instrumentation": "Instrumentation", "rating": "Rating", "recorder": "Recorder"}


#: SIGINT / SIGTERM received by a forked node process before its node's handlers were set
EARLY_SIGNALS: list[int] = []


def note_early_signal(signum, _frame) -> None:
    """The handler of a node process forked by thor_twin_nodes.lab until ``_run`` sets the
    node's own: the signal is kept, and the node stops as soon as it can (``_run``)."""
    EARLY_SIGNALS.append(signum)


def run_child(node_cls, argv: list[str], log_path: str):
    """The rest of a process forked by thor_twin_nodes.lab: output to the node's log, the node
    run as its own program, its exit status. Never returns."""
    try:
        fd = os.open(log_path, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o644)
        os.dup2(fd, 1)
        os.dup2(fd, 2)
        os.close(fd)
        _exit_process(node_cls.node_name, _run(node_cls, argv, own_process=True))
    except BaseException:  # noqa: BLE001 - a forked child must never return into the launcher
        traceback.print_exc()
        sys.stderr.flush()
        os._exit(1)


def _run(node_cls, args, own_process: bool = False) -> int:
    """The node's life in this process; ``own_process``: the process ends right after (its
    end is then bounded by arm_exit_watchdog)."""
    from rclpy.experimental import EventsExecutor

    name = node_cls.node_name
    argv = list(sys.argv if args is None else args)
    if not argv or argv[0].startswith("-"):
        argv = [name] + argv
    context = Context()
    node = None
    try:
        argv = with_default_params(argv)
        rclpy.init(args=argv, context=context, signal_handler_options=SignalHandlerOptions.NO)
        node = node_cls(context=context)
    except ThorTwinError as exc:
        print(f"{name}: error: {exc}", file=sys.stderr)
        context.try_shutdown()
        return exc.exit_code
    except Exception as exc:  # noqa: BLE001 - rcl rejects a malformed parameter file or argument
        print(f"{name}: error: cannot start: {type(exc).__name__}: {exc}", file=sys.stderr)
        context.try_shutdown()
        return EXIT_ERROR
    node.exit_watchdog = own_process
    stop: list[int] = []

    def on_signal(signum, _frame):
        stop.append(signum)
        node.stop_signal = signum
        if node.busy:  # blocked in a callback for seconds (loading kernels): stop that work now
            raise Stop(signum)

    previous = {s: signal.signal(s, on_signal) for s in EXIT_SIGNAL}
    if EARLY_SIGNALS:  # came while this forked process was starting (note_early_signal)
        on_signal(EARLY_SIGNALS[0], None)
    executor = EventsExecutor(context=context)
    executor.add_node(node)
    try:
        spin(executor, node, stop)
        code = node.exit_code
    except Stop as sig:
        node.get_logger().warning(f"stopped by {sig}")
        node.stop(f"{name} stopped by {sig}")
        code = EXIT_SIGNAL[sig.signum]
    finally:
        for s, h in previous.items():
            signal.signal(s, h)
        if own_process:
            arm_exit_watchdog(TEARDOWN_S + EXIT_WATCHDOG_MARGIN_S)
        _bounded_teardown(name, executor, node, context)
    return code


def _bounded_teardown(name: str, executor, node, context, limit_s: float = TEARDOWN_S) -> bool:
    """Leave the DDS graph politely (peers see the participant go) but never wait on it for
    more than ``limit_s``: the process ends with os._exit right after, and a teardown stuck in
    DDS (seen: about 1 run_lab.sh in 10 on the quiet machine, a node that had finished its work
    never exited, and run_lab.sh failed after its 120 s stop timeout) must not keep it alive.
    False (and a log line) when the teardown did not finish in time."""
    def teardown():
        executor.remove_node(node)
        executor.shutdown()
        node.destroy_node()
        context.try_shutdown()

    t0 = time.monotonic()
    worker = threading.Thread(target=teardown, name=f"{name}-teardown", daemon=True)
    worker.start()
    worker.join(limit_s)
    if worker.is_alive():
        print(f"{name}: DDS teardown did not finish within {limit_s:.0f} s; exiting without it", file=sys.stderr)
        return False
    if time.monotonic() - t0 > 1.0:  # for the record: how close a slow one came to the limit
        print(f"{name}: DDS teardown took {time.monotonic() - t0:.1f} s", file=sys.stderr)
    return True


def spin(executor, node, stop: list[int], nodes=None, deadline: float | None = None) -> bool:
    """Spin until ``node`` (or every node of ``nodes``) finished (True) or the monotonic
    ``deadline`` passed (False); raise Stop on a signal.

    The executor dispatches in C++ (``spin_until_future_complete``) instead of returning to a
    Python loop after every event: half the CPU per received message (30000 raw AccelStamped:
    0.51 vs 1.03 s). A steady timer completes the future once the node finished or a signal
    arrived (Python runs signal handlers between callbacks, so within CHECK_PERIOD_S)."""
    nodes = nodes or [node]
    done = Future()

    def late():
        return deadline is not None and time.monotonic() > deadline

    def check():
        for n in nodes:  # a node done with its part exits once the test is closed (LabNode._closing)
            n._closing()
        if (stop or late() or all(n.finished for n in nodes)) and not done.done():
            done.set_result(True)

    timer = node.create_timer(CHECK_PERIOD_S, check, clock=node.steady)
    try:
        while not all(n.finished for n in nodes):
            if stop:
                raise Stop(stop[0])
            if late():
                return False
            executor.spin_until_future_complete(done, timeout_sec=0.25)
    finally:
        node.destroy_timer(timer)
    return True


class StreamBuffers:
    """Raw per-sample messages of the channel topics as they arrive, continuity-checked in
    batches (a consumer's check: count and stamps per topic).

    A topic's subscription callback (``appender``) only appends the raw CDR message and, every
    POLL_EVERY messages, calls the node's ``on_batch`` (guarded; it calls ``poll``): the
    per-message check and progress report of before, one Python call chain per message, were
    a large part of the consumers' CPU above DDS's own (2 x 30000 messages per run). ``poll``
    checks what arrived since the last poll with one numpy comparison per topic (the same lost /
    duplicated / reordered errors, naming the sample) and reports progress (flow control) when
    every topic got further. The node's tick polls too (the tail of a test, late topics)."""

    def __init__(self, node_name: str, topics, on_progress=None):
        self.node_name = node_name
        self.on_progress = on_progress
        self.reported = 0
        self.raw: dict[str, list[bytes]] = {topic: [] for topic in topics}
        self.checks: dict[str, pipeline.SampleCheck] = {}
        self.expected = None

    def appender(self, topic: str, on_batch):
        """The subscription callback of ``topic``: appends the raw CDR message; ``on_batch()``
        after every POLL_EVERY of them."""
        raw = self.raw[topic]
        append = raw.append

        def on_message(msg: bytes) -> None:
            append(msg)
            if not len(raw) % POLL_EVERY:
                on_batch()
        return on_message

    def poll(self) -> int:
        """Check the messages that arrived since the last poll; report progress if every
        topic got further. Returns the samples received on every topic (``received``)."""
        for topic, check in self.checks.items():
            raw = self.raw[topic]
            if len(raw) > check.count:
                check.push_many(pipeline.stamps_of(raw[check.count:]))
        received = self.received
        if self.on_progress is not None and (received >= self.reported + PROGRESS_STEP
                                             or (received > self.reported and self.complete)):
            self.reported = received
            self.on_progress(received)
        return received

    def start(self, meta: dict) -> None:
        """Time base and topics from /test/metadata; checks what arrived before it."""
        self.expected = pipeline.expected_stamps(meta["time_base"])
        for topic in pipeline.topics_of(meta):
            self.raw.setdefault(topic, [])
            self.checks[topic] = pipeline.SampleCheck(topic, self.expected, f"{self.node_name}: ")
        self.poll()

    @property
    def complete(self) -> bool:
        return bool(self.checks) and all(c.complete for c in self.checks.values())

    @property
    def received(self) -> int:
        """Samples checked on every channel topic (the slowest topic's count)."""
        return min((c.count for c in self.checks.values()), default=0)

    def rows(self, topic: str):
        return bagio.cdr_rows(self.raw.get(topic, []))


#: messages of one topic between two checks of what arrived (StreamBuffers.poll), each of which
#: reports progress to the pulse generator's flow control (window_blocks x block_size samples)
POLL_EVERY = 10
#: samples between two progress reports of a consumer: each report is a message to every node
#: (5 deliveries, a JSON parse each), so one per sample (30000 per run) or per poll would cost
#: more than the flow control gains; the pulse generator keeps window_blocks x block_size ahead
PROGRESS_STEP = 20


def stream_topics(include_input: bool = True) -> dict[str, str]:
    """topic -> message type of every channel-map topic."""
    from thor_twin.channels import load_channel_map

    return {topic: msgtype for topic, (msgtype, specs) in load_channel_map().topics().items()
            if include_input or not all(s.group == "input" for s in specs)}


def run_in_process(node_classes, overrides: dict | None = None, timeout_s: float = 60.0,
                   domain_id: int | None = None) -> dict:
    """Run several nodes in one process (one isolated Context, one EventsExecutor) until each
    finished; for tests and for single-process use. ``overrides``: node name -> {param: value}.
    Returns node name -> node (finished, exit_code, error...)."""
    from rclpy.experimental import EventsExecutor
    from rclpy.parameter import Parameter

    context = Context()
    argv = with_default_params(["thor_twin_graph"])
    rclpy.init(args=argv, context=context, domain_id=domain_id, signal_handler_options=SignalHandlerOptions.NO)
    nodes = {}
    executor = EventsExecutor(context=context)
    try:
        for cls in node_classes:
            params = [Parameter(k, value=v) for k, v in ((overrides or {}).get(cls.node_name) or {}).items()]
            nodes[cls.node_name] = cls(context=context, parameter_overrides=params)
            executor.add_node(nodes[cls.node_name])
        first = next(iter(nodes.values()))
        if not spin(executor, first, [], list(nodes.values()), deadline=time.monotonic() + timeout_s):
            late = [name for name, n in nodes.items() if not n.finished]
            for n in nodes.values():
                if not n.finished:
                    n.stop("in-process run timed out")
            raise TransportError(f"in-process graph not finished within {timeout_s:g} s: {', '.join(late)}")
    finally:
        for n in nodes.values():
            executor.remove_node(n)
        executor.shutdown()
        for n in nodes.values():
            n.destroy_node()
        context.try_shutdown()
    return nodes
