"""rating: collects a whole test from the sensor topics and rates it.

Subscribes to every channel-map topic (raw CDR, continuity-checked per sample), and at the end
of the test builds the TestRecord, computes the injury criteria (:func:`thor_twin.injury.
injury_summary`) and, when a ``reference`` test bag is given, the objective rating of the twin
against it (:func:`thor_twin.rating.rate_tests`; CFC filtering per channel map happens there, as
post-processing). Publishes the results latched on /rating/results (diagnostic_msgs/
DiagnosticArray, reliable + transient-local) and writes the JSON report next to the run's bag.
"""
from __future__ import annotations

import sys
from pathlib import Path

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue

from thor_twin import pipeline
from thor_twin.io.bag import read_test_bag
from thor_twin.testdata import TestRecord

from ._common import LabNode, Param, StreamBuffers, message_class, numba_ready, run, stream_topics


class Rating(LabNode):
    node_name = "rating"
    PARAMS = {
        "reference": Param("", 'reference test bag to rate the twin against; "" = injury criteria and '
                           "transport only"),
        "metric": Param("iso18571", "iso18571 or cora"),
        "report_path": Param("", '"" = next to the recorder\'s bag (<bag>.rating.json)'),
    }

    @staticmethod
    def preload() -> None:
        LabNode.preload()
        numba_ready()
        import thor_twin.warmup  # noqa: F401 - rating_kernels (its imports: rating, injury, signals)
        from thor_twin.injury import hic  # noqa: F401
        from thor_twin.rating import cora  # noqa: F401
        from thor_twin.signals import cfc_filter  # noqa: F401

    def __init__(self, context=None, **kwargs):
        self.stream_types: dict[str, str] = stream_topics()  # topic -> message type
        self.subscribes = tuple(self.stream_types)
        super().__init__(self.node_name, context=context, **kwargs)
        reference = self.params["reference"]
        self.metric: str = self.params["metric"]
        self.report_path: str = self.params["report_path"]
        self.reference: TestRecord | None = read_test_bag(reference) if reference else None
        self.buffers = StreamBuffers(self.node_name, self.stream_types, self.report_progress)
        self.evaluation: dict | None = None  # what /rating/results says, once rated
        self.rated = False
        self.results_pub = self.publisher(DiagnosticArray, pipeline.RESULTS)
        for topic, msgtype in self.stream_types.items():
            self.subscribe(message_class(msgtype), topic, self.buffers.appender(topic, self.guard(self.buffers.poll)),
                           raw=True, guarded=False)
        self.follow_test()
        self.every(0.01, self.tick)

    def on_spec(self, doc):
        from thor_twin.warmup import rating_kernels

        with self.starting("loading the rating kernels"):
            rating_kernels()
        self.announce_ready(progress=True)

    def on_metadata(self, doc):
        self.buffers.start(doc)
        self.get_logger().info(f"metadata: {len(self.buffers.checks)} topics; {sum(map(len, self.buffers.raw.values()))} samples so far")

    def tick(self):
        if self.rated:  # results latched; stay until the recorder has them
            if self.delivered({pipeline.RESULTS: self.results_pub}, 1 << 62):
                self.finish(0)
            return
        self.buffers.poll()
        if self.status.get("state") != "end" or self.meta is None:
            return
        if not self.buffers.complete:
            self.check_end_timeout(self.buffers.checks.values())
            return
        self.get_logger().info(f"all samples received ({sum(c.count for c in self.buffers.checks.values())})")
        record = pipeline.record_from_rows(self.meta, self.buffers.rows)
        checks = self.buffers.checks
        transport = {"topics": len(checks), "messages": sum(c.count for c in checks.values()),
                     "lost": 0, "duplicated": 0, "reordered": 0,
                     "per_topic": {t: c.count for t, c in checks.items()}}
        rating = pipeline.rate(record, self.reference, self.metric) if self.reference is not None else None
        self.evaluation = pipeline.evaluate(record, self.reference, self.metric, transport, rating=rating)
        msg = DiagnosticArray()
        sec, nsec = divmod(int(self.buffers.expected[-1]), pipeline.NS)
        msg.header.stamp.sec, msg.header.stamp.nanosec = sec, nsec
        for entry in pipeline.diagnostics(self.evaluation):
            msg.status.append(DiagnosticStatus(
                level=bytes([entry["level"]]), name=entry["name"], message=entry["message"],
                hardware_id=f"thor_twin/{record.name}",
                values=[KeyValue(key=k, value=str(v)) for k, v in entry["values"].items()]))
        # the JSON report is on disk before the results go out (the recorder closes and checks
        # the bag on the results, and its summary reads that report); the HTML report with its
        # plots (seconds of matplotlib) is written after them
        path = self.report_target()
        if path is not None:
            pipeline.write_report(self.evaluation, path)
            self.get_logger().info(f"report: {path}")
        self.results_pub.publish(msg)
        if path is not None and rating is not None:  # against a reference: the HTML report beside it
            html = pipeline.write_html_report(self.evaluation, record, self.reference, rating, path)
            self.get_logger().info(f"report: {html}")
        for line in pipeline.summary_lines(self.evaluation):
            self.get_logger().info(line)
        self.rated = True

    def report_target(self) -> Path | None:
        if self.report_path:
            return Path(self.report_path)
        bag = (self.ready_docs.get("recorder") or {}).get("bag")
        return pipeline.report_path_for(bag) if bag else None


def main(args=None) -> int:
    return run(Rating, args)


if __name__ == "__main__":
    sys.exit(main())
