description: 'Synthetic reference test library: the thor_twin lab configuration (effects
  on, sensor realism on, seeded) over the reference test matrix. NOT real test data:
  use it for replay, rating, calibration and diagnosis until real tests exist.'
synthetic: true
regenerate: thor-twin reference --overwrite
storage: rosbag2 v9, MCAP, chunk compression zstd (<bag>.mcap; thor_twin.io.bag layout);
  /twin/markers at 500 Hz and /tf_static for a viewer (thor_twin.display)
lab_effects:
- pelvis_foam_rate
- pelvis_foam_hysteresis
- neck_damping
- seat_friction
- posture
- belt_slack
- sensor_mount_resonance
sensors: thor_twin.instrumentation.SensorConfig.lab(seed)
model_hash: 3f42f574ea0f9711
total_bytes: 29632178
max_bytes: 32000000
bags:
- bag: hia_6g_40ms_lab
  test: hia_6g_40ms
  rig: hia
  pulse:
    shape: half_sine
    peak_g: 6.0
    rise_s: 0.04
    onset_s: 0.005
    unit: g
  duration_s: 0.2
  config_hash: a21c46b8d843d384
  model_hash: 3f42f574ea0f9711
  effects:
    pelvis_foam_rate:
      coefficient: 5000.0
      exponent: 0.5
    pelvis_foam_hysteresis:
      fraction: 0.25
      rate_ref: 0.5
    neck_damping:
      oc_damping: 2.0
      puck_damping_ratio: 0.15
    seat_friction:
      mu: 0.4
      stick_stiffness: 200000.0
    posture:
      head_pitch_deg: 5.0
      thorax_pitch_deg: 3.0
    belt_slack:
      slack: 0.02
    sensor_mount_resonance:
      f0_hz: 300.0
      zeta: 0.05
  sensors: lab
  seed: 20240220
  synthetic: true
  channels: 36
  samples: 2000
  rate_hz: 10000.0
  bytes: 1169040
- bag: hia_6g_70ms_lab
  test: hia_6g_70ms
  rig: hia
  pulse:
    shape: half_sine
    peak_g: 6.0
    rise_s: 0.07
    onset_s: 0.005
    unit: g
  duration_s: 0.245
  config_hash: 7b51773a04df1227
  model_hash: 3f42f574ea0f9711
  effects:
    pelvis_foam_rate:
      coefficient: 5000.0
      exponent: 0.5
    pelvis_foam_hysteresis:
      fraction: 0.25
      rate_ref: 0.5
    neck_damping:
      oc_damping: 2.0
      puck_damping_ratio: 0.15
    seat_friction:
      mu: 0.4
      stick_stiffness: 200000.0
    posture:
      head_pitch_deg: 5.0
      thorax_pitch_deg: 3.0
    belt_slack:
      slack: 0.02
    sensor_mount_resonance:
      f0_hz: 300.0
      zeta: 0.05
  sensors: lab
  seed: 20268978
  synthetic: true
  channels: 36
  samples: 2450
  rate_hz: 10000.0
  bytes: 1427403
- bag: hia_6g_100ms_lab
  test: hia_6g_100ms
  rig: hia
  pulse:
    shape: half_sine
    peak_g: 6.0
    rise_s: 0.1
    onset_s: 0.005
    unit: g
  duration_s: 0.305
  config_hash: 23bde5b27614cb98
  model_hash: 3f42f574ea0f9711
  effects:
    pelvis_foam_rate:
      coefficient: 5000.0
      exponent: 0.5
    pelvis_foam_hysteresis:
      fraction: 0.25
      rate_ref: 0.5
    neck_damping:
      oc_damping: 2.0
      puck_damping_ratio: 0.15
    seat_friction:
      mu: 0.4
      stick_stiffness: 200000.0
    posture:
      head_pitch_deg: 5.0
      thorax_pitch_deg: 3.0
    belt_slack:
      slack: 0.02
    sensor_mount_resonance:
      f0_hz: 300.0
      zeta: 0.05
  sensors: lab
  seed: 20326965
  synthetic: true
  channels: 36
  samples: 3050
  rate_hz: 10000.0
  bytes: 1759324
- bag: hia_8g_40ms_lab
  test: hia_8g_40ms
  rig: hia
  pulse:
    shape: half_sine
    peak_g: 8.0
    rise_s: 0.04
    onset_s: 0.005
    unit: g
  duration_s: 0.2
  config_hash: a0af4c47dc414fab
  model_hash: 3f42f574ea0f9711
  effects:
    pelvis_foam_rate:
      coefficient: 5000.0
      exponent: 0.5
    pelvis_foam_hysteresis:
      fraction: 0.25
      rate_ref: 0.5
    neck_damping:
      oc_damping: 2.0
      puck_damping_ratio: 0.15
    seat_friction:
      mu: 0.4
      stick_stiffness: 200000.0
    posture:
      head_pitch_deg: 5.0
      thorax_pitch_deg: 3.0
    belt_slack:
      slack: 0.02
    sensor_mount_resonance:
      f0_hz: 300.0
      zeta: 0.05
  sensors: lab
  seed: 20252673
  synthetic: true
  channels: 36
  samples: 2000
  rate_hz: 10000.0
  bytes: 1178357
- bag: hia_8g_70ms_lab
  test: hia_8g_70ms
  rig: hia
  pulse:
    shape: half_sine
    peak_g: 8.0
    rise_s: 0.07
    onset_s: 0.005
    unit: g
  duration_s: 0.245
  config_hash: 3ebf44215c574eda
  model_hash: 3f42f574ea0f9711
  effects:
    pelvis_foam_rate:
      coefficient: 5000.0
      exponent: 0.5
    pelvis_foam_hysteresis:
      fraction: 0.25
      rate_ref: 0.5
    neck_damping:
      oc_damping: 2.0
      puck_damping_ratio: 0.15
    seat_friction:
      mu: 0.4
      stick_stiffness: 200000.0
    posture:
      head_pitch_deg: 5.0
      thorax_pitch_deg: 3.0
    belt_slack:
      slack: 0.02
    sensor_mount_resonance:
      f0_hz: 300.0
      zeta: 0.05
  sensors: lab
  seed: 20242607
  synthetic: true
  channels: 36
  samples: 2450
  rate_hz: 10000.0
  bytes: 1439788
- bag: hia_8g_100ms_lab
  test: hia_8g_100ms
  rig: hia
  pulse:
    shape: half_sine
    peak_g: 8.0
    rise_s: 0.1
    onset_s: 0.005
    unit: g
  duration_s: 0.305
  config_hash: 9a86802b90704984
  model_hash: 3f42f574ea0f9711
  effects:
    pelvis_foam_rate:
      coefficient: 5000.0
      exponent: 0.5
    pelvis_foam_hysteresis:
      fraction: 0.25
      rate_ref: 0.5
    neck_damping:
      oc_damping: 2.0
      puck_damping_ratio: 0.15
    seat_friction:
      mu: 0.4
      stick_stiffness: 200000.0
    posture:
      head_pitch_deg: 5.0
      thorax_pitch_deg: 3.0
    belt_slack:
      slack: 0.02
    sensor_mount_resonance:
      f0_hz: 300.0
      zeta: 0.05
  sensors: lab
  seed: 20244359
  synthetic: true
  channels: 36
  samples: 3050
  rate_hz: 10000.0
  bytes: 1774155
- bag: hia_10g_40ms_lab
  test: hia_10g_40ms
  rig: hia
  pulse:
    shape: half_sine
    peak_g: 10.0
    rise_s: 0.04
    onset_s: 0.005
    unit: g
  duration_s: 0.2
  config_hash: 62c6499619685708
  model_hash: 3f42f574ea0f9711
  effects:
    pelvis_foam_rate:
      coefficient: 5000.0
      exponent: 0.5
    pelvis_foam_hysteresis:
      fraction: 0.25
      rate_ref: 0.5
    neck_damping:
      oc_damping: 2.0
      puck_damping_ratio: 0.15
    seat_friction:
      mu: 0.4
      stick_stiffness: 200000.0
    posture:
      head_pitch_deg: 5.0
      thorax_pitch_deg: 3.0
    belt_slack:
      slack: 0.02
    sensor_mount_resonance:
      f0_hz: 300.0
      zeta: 0.05
  sensors: lab
  seed: 20268942
  synthetic: true
  channels: 36
  samples: 2000
  rate_hz: 10000.0
  bytes: 1182659
- bag: hia_10g_70ms_lab
  test: hia_10g_70ms
  rig: hia
  pulse:
    shape: half_sine
    peak_g: 10.0
    rise_s: 0.07
    onset_s: 0.005
    unit: g
  duration_s: 0.245
  config_hash: ec62efa387dbcb69
  model_hash: 3f42f574ea0f9711
  effects:
    pelvis_foam_rate:
      coefficient: 5000.0
      exponent: 0.5
    pelvis_foam_hysteresis:
      fraction: 0.25
      rate_ref: 0.5
    neck_damping:
      oc_damping: 2.0
      puck_damping_ratio: 0.15
    seat_friction:
      mu: 0.4
      stick_stiffness: 200000.0
    posture:
      head_pitch_deg: 5.0
      thorax_pitch_deg: 3.0
    belt_slack:
      slack: 0.02
    sensor_mount_resonance:
      f0_hz: 300.0
      zeta: 0.05
  sensors: lab
  seed: 20325536
  synthetic: true
  channels: 36
  samples: 2450
  rate_hz: 10000.0
  bytes: 1444143
- bag: hia_10g_100ms_lab
  test: hia_10g_100ms
  rig: hia
  pulse:
    shape: half_sine
    peak_g: 10.0
    rise_s: 0.1
    onset_s: 0.005
    unit: g
  duration_s: 0.305
  config_hash: 1e606ffcda2693a5
  model_hash: 3f42f574ea0f9711
  effects:
    pelvis_foam_rate:
      coefficient: 5000.0
      exponent: 0.5
    pelvis_foam_hysteresis:
      fraction: 0.25
      rate_ref: 0.5
    neck_damping:
      oc_damping: 2.0
      puck_damping_ratio: 0.15
    seat_friction:
      mu: 0.4
      stick_stiffness: 200000.0
    posture:
      head_pitch_deg: 5.0
      thorax_pitch_deg: 3.0
    belt_slack:
      slack: 0.02
    sensor_mount_resonance:
      f0_hz: 300.0
      zeta: 0.05
  sensors: lab
  seed: 20331899
  synthetic: true
  channels: 36
  samples: 3050
  rate_hz: 10000.0
  bytes: 1788447
- bag: vdt_6g_40ms_lab
  test: vdt_6g_40ms
  rig: vdt
  pulse:
    shape: half_sine
    peak_g: 6.0
    rise_s: 0.04
    onset_s: 0.005
    unit: g
  duration_s: 0.2
  config_hash: 77af1b903da2f564
  model_hash: 3f42f574ea0f9711
  effects:
    pelvis_foam_rate:
      coefficient: 5000.0
      exponent: 0.5
    pelvis_foam_hysteresis:
      fraction: 0.25
      rate_ref: 0.5
    neck_damping:
      oc_damping: 2.0
      puck_damping_ratio: 0.15
    seat_friction:
      mu: 0.4
      stick_stiffness: 200000.0
    posture:
      head_pitch_deg: 5.0
      thorax_pitch_deg: 3.0
    belt_slack:
      slack: 0.02
    sensor_mount_resonance:
      f0_hz: 300.0
      zeta: 0.05
  sensors: lab
  seed: 20282687
  synthetic: true
  channels: 36
  samples: 2000
  rate_hz: 10000.0
  bytes: 1152652
- bag: vdt_6g_70ms_lab
  test: vdt_6g_70ms
  rig: vdt
  pulse:
    shape: half_sine
    peak_g: 6.0
    rise_s: 0.07
    onset_s: 0.005
    unit: g
  duration_s: 0.245
  config_hash: 761de7ecfbf50160
  model_hash: 3f42f574ea0f9711
  effects:
    pelvis_foam_rate:
      coefficient: 5000.0
      exponent: 0.5
    pelvis_foam_hysteresis:
      fraction: 0.25
      rate_ref: 0.5
    neck_damping:
      oc_damping: 2.0
      puck_damping_ratio: 0.15
    seat_friction:
      mu: 0.4
      stick_stiffness: 200000.0
    posture:
      head_pitch_deg: 5.0
      thorax_pitch_deg: 3.0
    belt_slack:
      slack: 0.02
    sensor_mount_resonance:
      f0_hz: 300.0
      zeta: 0.05
  sensors: lab
  seed: 20260177
  synthetic: true
  channels: 36
  samples: 2450
  rate_hz: 10000.0
  bytes: 1396745
- bag: vdt_6g_100ms_lab
  test: vdt_6g_100ms
  rig: vdt
  pulse:
    shape: half_sine
    peak_g: 6.0
    rise_s: 0.1
    onset_s: 0.005
    unit: g
  duration_s: 0.305
  config_hash: ed6cf715e3a87f96
  model_hash: 3f42f574ea0f9711
  effects:
    pelvis_foam_rate:
      coefficient: 5000.0
      exponent: 0.5
    pelvis_foam_hysteresis:
      fraction: 0.25
      rate_ref: 0.5
    neck_damping:
      oc_damping: 2.0
      puck_damping_ratio: 0.15
    seat_friction:
      mu: 0.4
      stick_stiffness: 200000.0
    posture:
      head_pitch_deg: 5.0
      thorax_pitch_deg: 3.0
    belt_slack:
      slack: 0.02
    sensor_mount_resonance:
      f0_hz: 300.0
      zeta: 0.05
  sensors: lab
  seed: 20288956
  synthetic: true
  channels: 36
  samples: 3050
  rate_hz: 10000.0
  bytes: 1718282
- bag: vdt_8g_40ms_lab
  test: vdt_8g_40ms
  rig: vdt
  pulse:
    shape: half_sine
    peak_g: 8.0
    rise_s: 0.04
    onset_s: 0.005
    unit: g
  duration_s: 0.2
  config_hash: e7e17067b7b1358b
  model_hash: 3f42f574ea0f9711
  effects:
    pelvis_foam_rate:
      coefficient: 5000.0
      exponent: 0.5
    pelvis_foam_hysteresis:
      fraction: 0.25
      rate_ref: 0.5
    neck_damping:
      oc_damping: 2.0
      puck_damping_ratio: 0.15
    seat_friction:
      mu: 0.4
      stick_stiffness: 200000.0
    posture:
      head_pitch_deg: 5.0
      thorax_pitch_deg: 3.0
    belt_slack:
      slack: 0.02
    sensor_mount_resonance:
      f0_hz: 300.0
      zeta: 0.05
  sensors: lab
  seed: 20320578
  synthetic: true
  channels: 36
  samples: 2000
  rate_hz: 10000.0
  bytes: 1169948
- bag: vdt_8g_70ms_lab
  test: vdt_8g_70ms
  rig: vdt
  pulse:
    shape: half_sine
    peak_g: 8.0
    rise_s: 0.07
    onset_s: 0.005
    unit: g
  duration_s: 0.245
  config_hash: e720ea7bb663fbc3
  model_hash: 3f42f574ea0f9711
  effects:
    pelvis_foam_rate:
      coefficient: 5000.0
      exponent: 0.5
    pelvis_foam_hysteresis:
      fraction: 0.25
      rate_ref: 0.5
    neck_damping:
      oc_damping: 2.0
      puck_damping_ratio: 0.15
    seat_friction:
      mu: 0.4
      stick_stiffness: 200000.0
    posture:
      head_pitch_deg: 5.0
      thorax_pitch_deg: 3.0
    belt_slack:
      slack: 0.02
    sensor_mount_resonance:
      f0_hz: 300.0
      zeta: 0.05
  sensors: lab
  seed: 20244044
  synthetic: true
  channels: 36
  samples: 2450
  rate_hz: 10000.0
  bytes: 1414982
- bag: vdt_8g_100ms_lab
  test: vdt_8g_100ms
  rig: vdt
  pulse:
    shape: half_sine
    peak_g: 8.0
    rise_s: 0.1
    onset_s: 0.005
    unit: g
  duration_s: 0.305
  config_hash: dbe8b6adadb297b3
  model_hash: 3f42f574ea0f9711
  effects:
    pelvis_foam_rate:
      coefficient: 5000.0
      exponent: 0.5
    pelvis_foam_hysteresis:
      fraction: 0.25
      rate_ref: 0.5
    neck_damping:
      oc_damping: 2.0
      puck_damping_ratio: 0.15
    seat_friction:
      mu: 0.4
      stick_stiffness: 200000.0
    posture:
      head_pitch_deg: 5.0
      thorax_pitch_deg: 3.0
    belt_slack:
      slack: 0.02
    sensor_mount_resonance:
      f0_hz: 300.0
      zeta: 0.05
  sensors: lab
  seed: 20264270
  synthetic: true
  channels: 36
  samples: 3050
  rate_hz: 10000.0
  bytes: 1726733
- bag: vdt_10g_40ms_lab
  test: vdt_10g_40ms
  rig: vdt
  pulse:
    shape: half_sine
    peak_g: 10.0
    rise_s: 0.04
    onset_s: 0.005
    unit: g
  duration_s: 0.2
  config_hash: 68cde7a20d62af39
  model_hash: 3f42f574ea0f9711
  effects:
    pelvis_foam_rate:
      coefficient: 5000.0
      exponent: 0.5
    pelvis_foam_hysteresis:
      fraction: 0.25
      rate_ref: 0.5
    neck_damping:
      oc_damping: 2.0
      puck_damping_ratio: 0.15
    seat_friction:
      mu: 0.4
      stick_stiffness: 200000.0
    posture:
      head_pitch_deg: 5.0
      thorax_pitch_deg: 3.0
    belt_slack:
      slack: 0.02
    sensor_mount_resonance:
      f0_hz: 300.0
      zeta: 0.05
  sensors: lab
  seed: 20303623
  synthetic: true
  channels: 36
  samples: 2000
  rate_hz: 10000.0
  bytes: 1178593
- bag: vdt_10g_70ms_lab
  test: vdt_10g_70ms
  rig: vdt
  pulse:
    shape: half_sine
    peak_g: 10.0
    rise_s: 0.07
    onset_s: 0.005
    unit: g
  duration_s: 0.245
  config_hash: 591ac13da6a69971
  model_hash: 3f42f574ea0f9711
  effects:
    pelvis_foam_rate:
      coefficient: 5000.0
      exponent: 0.5
    pelvis_foam_hysteresis:
      fraction: 0.25
      rate_ref: 0.5
    neck_damping:
      oc_damping: 2.0
      puck_damping_ratio: 0.15
    seat_friction:
      mu: 0.4
      stick_stiffness: 200000.0
    posture:
      head_pitch_deg: 5.0
      thorax_pitch_deg: 3.0
    belt_slack:
      slack: 0.02
    sensor_mount_resonance:
      f0_hz: 300.0
      zeta: 0.05
  sensors: lab
  seed: 20275081
  synthetic: true
  channels: 36
  samples: 2450
  rate_hz: 10000.0
  bytes: 1431136
- bag: vdt_10g_100ms_lab
  test: vdt_10g_100ms
  rig: vdt
  pulse:
    shape: half_sine
    peak_g: 10.0
    rise_s: 0.1
    onset_s: 0.005
    unit: g
  duration_s: 0.305
  config_hash: 7f09328631151f62
  model_hash: 3f42f574ea0f9711
  effects:
    pelvis_foam_rate:
      coefficient: 5000.0
      exponent: 0.5
    pelvis_foam_hysteresis:
      fraction: 0.25
      rate_ref: 0.5
    neck_damping:
      oc_damping: 2.0
      puck_damping_ratio: 0.15
    seat_friction:
      mu: 0.4
      stick_stiffness: 200000.0
    posture:
      head_pitch_deg: 5.0
      thorax_pitch_deg: 3.0
    belt_slack:
      slack: 0.02
    sensor_mount_resonance:
      f0_hz: 300.0
      zeta: 0.05
  sensors: lab
  seed: 20273942
  synthetic: true
  channels: 36
  samples: 3050
  rate_hz: 10000.0
  bytes: 1729956
- bag: drop_trapezoid_a_lab
  test: drop_trapezoid_a
  rig: drop_tower
  pulse:
    shape: trapezoid
    peak_g: 10.0
    rise_s: 0.01
    plateau_s: 0.03
    fall_s: 0.01
    onset_s: 0.005
    unit: g
  duration_s: 0.2
  config_hash: c228abdfe5ea4b5e
  model_hash: 3f42f574ea0f9711
  effects:
    pelvis_foam_rate:
      coefficient: 5000.0
      exponent: 0.5
    pelvis_foam_hysteresis:
      fraction: 0.25
      rate_ref: 0.5
    neck_damping:
      oc_damping: 2.0
      puck_damping_ratio: 0.15
    seat_friction:
      mu: 0.4
      stick_stiffness: 200000.0
    posture:
      head_pitch_deg: 5.0
      thorax_pitch_deg: 3.0
    belt_slack:
      slack: 0.02
    sensor_mount_resonance:
      f0_hz: 300.0
      zeta: 0.05
  sensors: lab
  seed: 20309812
  synthetic: true
  channels: 36
  samples: 2000
  rate_hz: 10000.0
  bytes: 1175252
- bag: drop_trapezoid_b_lab
  test: drop_trapezoid_b
  rig: drop_tower
  pulse:
    shape: trapezoid
    peak_g: 20.0
    rise_s: 0.015
    plateau_s: 0.02
    fall_s: 0.015
    onset_s: 0.005
    unit: g
  duration_s: 0.2
  config_hash: a44d3adc35325d25
  model_hash: 3f42f574ea0f9711
  effects:
    pelvis_foam_rate:
      coefficient: 5000.0
      exponent: 0.5
    pelvis_foam_hysteresis:
      fraction: 0.25
      rate_ref: 0.5
    neck_damping:
      oc_damping: 2.0
      puck_damping_ratio: 0.15
    seat_friction:
      mu: 0.4
      stick_stiffness: 200000.0
    posture:
      head_pitch_deg: 5.0
      thorax_pitch_deg: 3.0
    belt_slack:
      slack: 0.02
    sensor_mount_resonance:
      f0_hz: 300.0
      zeta: 0.05
  sensors: lab
  seed: 20339470
  synthetic: true
  channels: 36
  samples: 2000
  rate_hz: 10000.0
  bytes: 1193284
- bag: drop_halfsine_orion_lab
  test: drop_halfsine_orion
  rig: drop_tower
  pulse:
    shape: half_sine
    peak_g: 12.0
    rise_s: 0.035
    onset_s: 0.005
    unit: g
  duration_s: 0.2
  config_hash: 1a28de70140d165e
  model_hash: 3f42f574ea0f9711
  effects:
    pelvis_foam_rate:
      coefficient: 5000.0
      exponent: 0.5
    pelvis_foam_hysteresis:
      fraction: 0.25
      rate_ref: 0.5
    neck_damping:
      oc_damping: 2.0
      puck_damping_ratio: 0.15
    seat_friction:
      mu: 0.4
      stick_stiffness: 200000.0
    posture:
      head_pitch_deg: 5.0
      thorax_pitch_deg: 3.0
    belt_slack:
      slack: 0.02
    sensor_mount_resonance:
      f0_hz: 300.0
      zeta: 0.05
  sensors: lab
  seed: 20273343
  synthetic: true
  channels: 36
  samples: 2000
  rate_hz: 10000.0
  bytes: 1181299
