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
model_hash: b632bf0b17d02b82
total_bytes: 29653942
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
  config_hash: 2b7ff36c2da76a78
  model_hash: b632bf0b17d02b82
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
  bytes: 1174186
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
  config_hash: bc1bd8da6def4573
  model_hash: b632bf0b17d02b82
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
  bytes: 1429460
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
  config_hash: 7f4634d24f3044a2
  model_hash: b632bf0b17d02b82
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
  bytes: 1763170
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
  config_hash: af1b773ca23d0965
  model_hash: b632bf0b17d02b82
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
  bytes: 1179343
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
  config_hash: 72ef75a9daf20a29
  model_hash: b632bf0b17d02b82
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
  bytes: 1441277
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
  config_hash: 6b71e81c2b6f7b48
  model_hash: b632bf0b17d02b82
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
  bytes: 1774599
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
  config_hash: b138332398b91155
  model_hash: b632bf0b17d02b82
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
  bytes: 1185350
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
  config_hash: fa824d6f7455e470
  model_hash: b632bf0b17d02b82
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
  bytes: 1442591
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
  config_hash: 8f1e280b2c51c57a
  model_hash: b632bf0b17d02b82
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
  bytes: 1786780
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
  config_hash: 52433399981c047c
  model_hash: b632bf0b17d02b82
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
  bytes: 1153107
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
  config_hash: 30e03efe94209007
  model_hash: b632bf0b17d02b82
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
  bytes: 1400850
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
  config_hash: b34e7802854898a5
  model_hash: b632bf0b17d02b82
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
  bytes: 1716302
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
  config_hash: 1affe0ef810253cc
  model_hash: b632bf0b17d02b82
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
  bytes: 1174203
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
  config_hash: 49945385fac809d0
  model_hash: b632bf0b17d02b82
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
  bytes: 1411621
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
  config_hash: 33c7e2bc225e90e6
  model_hash: b632bf0b17d02b82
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
  bytes: 1726817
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
  config_hash: 5444afba033798c1
  model_hash: b632bf0b17d02b82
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
  bytes: 1179957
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
  config_hash: 6fac5c76e5f90c98
  model_hash: b632bf0b17d02b82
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
  bytes: 1429983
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
  config_hash: 3f684dc3e31a3f8e
  model_hash: b632bf0b17d02b82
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
  bytes: 1732744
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
  config_hash: 03d73eea38b6690c
  model_hash: b632bf0b17d02b82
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
  bytes: 1176115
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
  config_hash: 98860b4bfdcdbf15
  model_hash: b632bf0b17d02b82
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
  bytes: 1193575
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
  config_hash: 511037d73741d0a8
  model_hash: b632bf0b17d02b82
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
  bytes: 1181912
