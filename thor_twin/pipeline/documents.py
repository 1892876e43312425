"""The JSON documents the nodes exchange in std_msgs/String: /test/spec, /test/metadata (the
thor_twin.bag/1 document read_test_bag reads), /lab/ready and the rest."""
from __future__ import annotations

import json

import numpy as np

from ..channels import ChannelMap
from ..errors import TransportError
from ..io import bag as bagio

# ---------------------------------------------------------------------------------------------
# the documents the nodes exchange (JSON in std_msgs/String)


def dumps(doc: dict) -> str:
    return json.dumps(doc, default=bagio.json_default)


def loads(text: str, topic: str) -> dict:
    try:
        doc = json.loads(text)
    except json.JSONDecodeError as exc:
        raise TransportError(f"topic {topic}: message is not JSON ({exc})") from None
    if not isinstance(doc, dict):
        raise TransportError(f"topic {topic}: expected a JSON object")
    return doc


def spec_doc(test, t: np.ndarray, sled: dict, source: dict) -> dict:
    """The /test/spec document: the test, its time base and where the sled input comes from."""
    return {"test": test.name, "test_spec": test.to_dict(), "time_base": bagio.time_base(t),
            "input_channels": sorted(sled), "source": source}


def test_spec_of(doc: dict):
    """The TestSpec of a /test/spec or /test/metadata document."""
    from ..pulses import spec_of_metadata

    meta = doc if "test_spec" in doc else (doc.get("metadata") or {})
    if not isinstance(meta.get("test_spec"), dict):
        raise TransportError("test document carries no test_spec")
    return spec_of_metadata(meta, doc.get("test") or doc.get("name"))


def expected_stamps(time_base: dict) -> np.ndarray:
    t = float(time_base["t0"]) + np.arange(int(time_base["n"])) * float(time_base["dt"])
    return bagio.stamps_ns(t, int(time_base.get("stamp_offset_ns", 0)))


def channel_entries(codes_units: dict[str, str], channel_map: ChannelMap | None = None) -> dict:
    """{code: {unit, topic, field}} of the codes that travel on channel-map topics."""
    out = {}
    for plan in bagio.plan_topics(list(codes_units), channel_map):
        for code, fld in zip(plan.codes, plan.fields):
            out[code] = {"unit": codes_units[code], "topic": plan.topic, "field": fld}
    return out


def metadata_doc(spec: dict, channels: dict, metadata: dict) -> dict:
    """The /test/metadata document (format thor_twin.bag/1, what read_test_bag reads)."""
    return {"format": bagio.FORMAT, "name": spec["test"], "metadata": metadata,
            "time_base": spec["time_base"], "channels": channels}


def topics_of(doc: dict) -> dict[str, list[str]]:
    """topic -> codes of a /test/metadata document, in document order."""
    out: dict[str, list[str]] = {}
    for code, ch in doc["channels"].items():
        out.setdefault(ch["topic"], []).append(code)
    return out
