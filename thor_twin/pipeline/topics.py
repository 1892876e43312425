"""Topic names of the lab graph and their QoS profiles (msg_configs/qos.yaml)."""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import yaml

from ..errors import ConfigError
from ..io import bag as bagio
from ..paths import config_file

CLOCK = "/clock"
SPEC = "/test/spec"
READY = "/lab/ready"
PROGRESS = "/lab/progress"
HEARTBEAT = "/lab/heartbeat"  # 'alive, loading ...' of a node not ready yet (default stream QoS)
METADATA = bagio.METADATA_TOPIC
STATUS = "/test/status"
TRUTH = "/twin/truth"
MARKERS = "/twin/markers"
RESULTS = "/rating/results"
SLED_TOPIC = "/sled/accel"
CONTROL_TOPICS = (SPEC, READY, METADATA, STATUS)


# ---------------------------------------------------------------------------------------------
# QoS profiles (msg_configs/qos.yaml)

_QOS_KEYS = {"reliability": ("reliable", "best_effort"),
             "history": ("keep_all", "keep_last"),
             "durability": ("volatile", "transient_local")}


@dataclass(frozen=True, kw_only=True)
class QosSpec:
    """A QoS profile as the config states it (the nodes turn it into rclpy QoSProfile)."""

    name: str
    reliability: str
    history: str
    durability: str
    depth: int

    def rosbags_qos(self):
        """The rosbags Qos of this profile, as recorded in metadata.yaml (offered QoS)."""
        return bagio.rosbags_qos(self.history, self.depth if self.history == "keep_last" else 0,
                                 self.reliability, self.durability)


@dataclass(frozen=True, kw_only=True)
class QosConfig:
    """msg_configs/qos.yaml: the profiles by name, topic (or ``prefix/*``) -> profile name, and
    the profile of every other topic."""

    profiles: dict
    topics: dict
    default: str
    source: str = ""

    def for_topic(self, topic: str) -> QosSpec:
        name = self.topics.get(topic)
        if name is None:
            name = next((p for pre, p in self.topics.items() if pre.endswith("/*") and topic.startswith(pre[:-1])),
                        self.default)
        return self.profiles[name]


def load_qos_config(path: str | Path | None = None) -> QosConfig:
    """Read and validate msg_configs/qos.yaml (profiles, topic -> profile, default)."""
    path = Path(path) if path is not None else config_file("qos.yaml")
    if not path.is_file():
        raise ConfigError(f"QoS config missing: {path}")
    try:
        data = yaml.safe_load(path.read_text())
    except yaml.YAMLError as exc:
        raise ConfigError(f"QoS config {path} is not valid YAML: {exc}") from None
    if not isinstance(data, dict) or not isinstance(data.get("profiles"), dict):
        raise ConfigError(f"QoS config {path}: expected a mapping with 'profiles'")
    profiles = {}
    for name, entry in data["profiles"].items():
        if not isinstance(entry, dict):
            raise ConfigError(f"QoS config {path}: profile {name} must be a mapping")
        values = {}
        for key, allowed in _QOS_KEYS.items():
            v = str(entry.get(key, allowed[0])).lower()
            if v not in allowed:
                raise ConfigError(f"QoS config {path}: profile {name}: {key} {v!r} not in {allowed}")
            values[key] = v
        depth = entry.get("depth", 1)
        if not isinstance(depth, int) or depth < 1:
            raise ConfigError(f"QoS config {path}: profile {name}: depth {depth!r} must be an integer >= 1")
        profiles[name] = QosSpec(name=name, depth=depth, **values)
    topics = data.get("topics") or {}
    default = data.get("default")
    for topic, name in list(topics.items()) + [("default", default)]:
        if name not in profiles:
            raise ConfigError(f"QoS config {path}: {topic} uses unknown profile {name!r} (known: {sorted(profiles)})")
    return QosConfig(profiles=profiles, topics=dict(topics), default=default, source=str(path))
