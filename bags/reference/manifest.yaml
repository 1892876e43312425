description: 'Synthetic reference test library: the thor_twin lab configuration (effects
  on, sensor realism on, seeded) over the reference test matrix. NOT real test data:
  use it for replay, rating, calibration and diagnosis until real tests exist.'
synthetic: true
regenerate: thor-twin reference --overwrite
storage: rosbag2 v9, MCAP, rosbag2 file compression zstd (<bag>.mcap.zstd; thor_twin.io.bag
  layout)
lab_effects:
- pelvis_foam_rate
- pelvis_foam_hysteresis
- neck_damping
- seat_friction
- posture
- belt_slack
- sensor_mount_resonance
sensors: thor_twin.instrumentation.SensorConfig.lab(seed)
model_hash: 7ac77da727172e7c
total_bytes: 14980924
max_bytes: 20000000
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
  config_hash: 63db29e19567432f
  model_hash: 7ac77da727172e7c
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
  bytes: 594026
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
  config_hash: dba390f5979a6613
  model_hash: 7ac77da727172e7c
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
  bytes: 721613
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
  config_hash: 759add96b2e2aee4
  model_hash: 7ac77da727172e7c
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
  bytes: 883598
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
  config_hash: 21624ab6e4a23ea1
  model_hash: 7ac77da727172e7c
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
  bytes: 599655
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
  config_hash: 76910af987726476
  model_hash: 7ac77da727172e7c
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
  bytes: 731796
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
  config_hash: 3a68412c4cc4bbe6
  model_hash: 7ac77da727172e7c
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
  bytes: 895345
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
  config_hash: b2baab1d4db5d77f
  model_hash: 7ac77da727172e7c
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
  bytes: 605455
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
  config_hash: 22b50e39a9de4cd0
  model_hash: 7ac77da727172e7c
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
  bytes: 739658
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
  config_hash: f64c300c16b4100e
  model_hash: 7ac77da727172e7c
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
  bytes: 912795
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
  config_hash: 6f1aa6f19ac665b0
  model_hash: 7ac77da727172e7c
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
  bytes: 578377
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
  config_hash: fac8a583cd7243ca
  model_hash: 7ac77da727172e7c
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
  bytes: 698711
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
  config_hash: bb9d9c0a2434b0bb
  model_hash: 7ac77da727172e7c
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
  bytes: 843871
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
  config_hash: 62db9451ba254629
  model_hash: 7ac77da727172e7c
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
  bytes: 595076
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
  config_hash: 20d57f26e20c753f
  model_hash: 7ac77da727172e7c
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
  bytes: 708777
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
  config_hash: b2a13f3fb16e3b54
  model_hash: 7ac77da727172e7c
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
  bytes: 854851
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
  config_hash: a0f24948144b42c7
  model_hash: 7ac77da727172e7c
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
  bytes: 602421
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
  config_hash: c41826f581389dfa
  model_hash: 7ac77da727172e7c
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
  bytes: 724549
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
  config_hash: ab5e8ea3eb598be7
  model_hash: 7ac77da727172e7c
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
  bytes: 865802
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
  config_hash: a0c16370e509b238
  model_hash: 7ac77da727172e7c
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
  bytes: 596241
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
  config_hash: f07453589c5fab37
  model_hash: 7ac77da727172e7c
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
  bytes: 622313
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
  config_hash: 96fbb97e90a5f4c0
  model_hash: 7ac77da727172e7c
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
  bytes: 605994
