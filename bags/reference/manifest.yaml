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
model_hash: fc558d72f7ddac7a
total_bytes: 29745870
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
  config_hash: 8c734ea8a10898ad
  model_hash: fc558d72f7ddac7a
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
  bytes: 1175998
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
  config_hash: 1248f675a990932b
  model_hash: fc558d72f7ddac7a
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
  bytes: 1432717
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
  config_hash: 9c71b37024da1d70
  model_hash: fc558d72f7ddac7a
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
  bytes: 1763457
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
  config_hash: 547cbb4f40848f3c
  model_hash: fc558d72f7ddac7a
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
  bytes: 1179736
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
  config_hash: 07f7a30585151b56
  model_hash: fc558d72f7ddac7a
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
  bytes: 1442892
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
  config_hash: a74b660b943c9b90
  model_hash: fc558d72f7ddac7a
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
  bytes: 1775939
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
  config_hash: c66e4d50e5656e62
  model_hash: fc558d72f7ddac7a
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
  bytes: 1184152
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
  config_hash: 478f389bf7a81e1e
  model_hash: fc558d72f7ddac7a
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
  bytes: 1450356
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
  config_hash: 6d47217be725999d
  model_hash: fc558d72f7ddac7a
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
  bytes: 1792331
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
  config_hash: a6a4b7324dd17e06
  model_hash: fc558d72f7ddac7a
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
  bytes: 1161749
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
  config_hash: b1bece420b0b190b
  model_hash: fc558d72f7ddac7a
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
  bytes: 1409015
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
  config_hash: a6652828f6039741
  model_hash: fc558d72f7ddac7a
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
  bytes: 1722443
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
  config_hash: 156111ab562b192d
  model_hash: fc558d72f7ddac7a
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
  bytes: 1175571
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
  config_hash: 61914aa6af0a6cea
  model_hash: fc558d72f7ddac7a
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
  bytes: 1422190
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
  config_hash: f6f3dfb0c9fae7fe
  model_hash: fc558d72f7ddac7a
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
  bytes: 1732274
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
  config_hash: f127083b79a31783
  model_hash: fc558d72f7ddac7a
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
  bytes: 1182580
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
  config_hash: dfab8e2eac60378c
  model_hash: fc558d72f7ddac7a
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
  bytes: 1439108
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
  config_hash: bc60d63777472efc
  model_hash: fc558d72f7ddac7a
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
  bytes: 1742582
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
  config_hash: 97933268742e241e
  model_hash: fc558d72f7ddac7a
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
  bytes: 1177418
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
  config_hash: 8e9e1a5dd9773224
  model_hash: fc558d72f7ddac7a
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
  bytes: 1198540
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
  config_hash: f13b6b6c9d1d17b9
  model_hash: fc558d72f7ddac7a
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
  bytes: 1184822
