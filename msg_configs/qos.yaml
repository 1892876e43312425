# QoS profiles of the lab pipeline (thor_twin.pipeline.load_qos_config reads this; the recorder
# writes the offered profile of each topic into the bag's metadata.yaml).
# Pipeline streams are reliable and lossless (KEEP_ALL: DDS back-pressure instead of loss; a
# best-effort sensor_data profile lost > 95 % of a 2000-message burst on this machine, reliable
# KEEP_ALL lost none, DESIGN.md §4). /clock is best-effort depth 1 as in ROS 2; test documents and
# results are latched (reliable + transient-local) so that a late subscriber still gets them.
profiles:
  stream:
    reliability: reliable
    history: keep_all
    durability: volatile
  clock:
    reliability: best_effort
    history: keep_last
    depth: 1
    durability: volatile
  latched:
    reliability: reliable
    history: keep_last
    depth: 1
    durability: transient_local
  # display topics (markers for RViz / Foxglove): best effort, keep the last few, so that a slow
  # viewer drops frames instead of throttling the run through reliable back-pressure
  display:
    reliability: best_effort
    history: keep_last
    depth: 10
    durability: volatile
  # several writers on one topic (every node announces itself / may abort the test): a reader
  # of depth 1 would keep only the last writer's message of a burst
  latched_shared:
    reliability: reliable
    history: keep_last
    depth: 32
    durability: transient_local
topics:
  /clock: clock
  /test/spec: latched
  /test/metadata: latched
  /test/status: latched_shared
  /lab/ready: latched_shared
  /lab/progress: stream
  /rating/*: latched
  /twin/markers: display
  /tf_static: latched
  /twin/truth: stream
default: stream
