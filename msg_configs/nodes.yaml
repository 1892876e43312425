# Parameters of the thor_twin nodes (ROS 2 parameter file; `/**/NODE:` matches the node in any
# namespace). A node started without --params-file loads this file; run_lab.sh passes it
# explicitly and adds per-run values (-p test:=..., -p bag_path:=...).
# Every node: use_sim_time (they run on the pulse generator's /clock), start_timeout_s (waiting
# for the graph before the test), end_timeout_s (waiting for missing samples after the test end:
# then a TransportError names the topic and the first missing sample), compile_timeout_s (waiting
# for a node that reports it is alive and loading: numba compiling kernels on a cold cache).
# The values here are the nodes' declared defaults (each node's PARAMS table in nodes/*.py, with
# a description and range per parameter: `ros2 param describe`); tests/test_nodes.py checks that
# both agree.
/**/pulse_generator:
  ros__parameters:
    use_sim_time: true
    test: ""                 # test of msg_configs/test_matrix.yaml; "" = its default_test
    source: ""               # a recorded test bag whose sled channel to replay; "" = nominal pulse
    rate_hz: 10000.0         # DAQ / solver output rate (the lab records at 10 kHz)
    block_size: 20           # samples per /clock tick and per flow-control step (2 ms at 10 kHz)
    window_blocks: 2         # flow control: blocks the sled may run ahead of the slowest consumer
                             # (in flight <= 2 x 20 x 10 topics = 400 messages per reader, below
                             # the 512-message Fast DDS shared-memory port queue: no overrun, no
                             # 3 s reliable repair)
    wait_for_nodes: [dummy_solver, instrumentation, rating, recorder]
    start_timeout_s: 60.0
    end_timeout_s: 20.0
    compile_timeout_s: 900.0
/**/dummy_solver:
  ros__parameters:
    use_sim_time: true
    block_size: 20           # sled samples per SolverSession.step (the pulse generator's block)
    effects: ""              # JSON {effect: {param: value}} or [names]; "" = baseline model
    params: ""               # JSON {"part.param": value}; "" = model file values
    lab: false               # lab configuration of the model (synthetic "physical lab")
    seed: -1                 # -1 = none
    marker_rate_hz: 50.0     # /twin/markers display rate (sim time); 0 = off
    start_timeout_s: 60.0
    end_timeout_s: 20.0
    compile_timeout_s: 900.0
/**/instrumentation:
  ros__parameters:
    use_sim_time: true
    sensor_config: auto      # auto: as the solver run (lab=true: the lab DAQ from its seed, plus
                             # sensor-layer effects; else ideal = identity, streamed per block);
                             # ideal or lab (with this node's seed) override it
    seed: -1
    start_timeout_s: 60.0
    end_timeout_s: 20.0
    compile_timeout_s: 900.0
/**/rating:
  ros__parameters:
    use_sim_time: true
    reference: ""            # reference test bag to rate the twin against; "" = injury + transport only
    metric: iso18571         # iso18571 or cora
    report_path: ""          # "" = next to the recorder's bag (<bag>.rating.json)
    start_timeout_s: 60.0
    end_timeout_s: 20.0
    compile_timeout_s: 900.0
/**/recorder:
  ros__parameters:
    use_sim_time: true
    bag_path: ""             # "" = bags/runs/<test>_<date-time> (thor_twin.paths.runs_dir())
    wait_for_rating: true    # close the bag once /rating/results is in
    compression: zstd        # MCAP chunk compression: zstd or ""
    summary_path: ""         # read the complete bag back and write the run summary here; "" = no check
    start_timeout_s: 60.0
    end_timeout_s: 20.0
    compile_timeout_s: 900.0
