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
model_hash: 442a10b48e406ad6
total_bytes: 29651192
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
  config_hash: 64dafeeb118b38be
  model_hash: 442a10b48e406ad6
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
  bytes: 1173987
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
  config_hash: 63d07e8236be7967
  model_hash: 442a10b48e406ad6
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
  bytes: 1428660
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
  config_hash: 3edf4e8cf888bb0d
  model_hash: 442a10b48e406ad6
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
  bytes: 1760939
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
  config_hash: a38d3771e37c735a
  model_hash: 442a10b48e406ad6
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
  bytes: 1179745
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
  config_hash: 232ec0683b9c033f
  model_hash: 442a10b48e406ad6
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
  bytes: 1441033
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
  config_hash: e7afa2ae89974572
  model_hash: 442a10b48e406ad6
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
  bytes: 1773542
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
  config_hash: eedadf842ea64caf
  model_hash: 442a10b48e406ad6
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
  bytes: 1184770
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
  config_hash: 10f235843ae81702
  model_hash: 442a10b48e406ad6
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
  bytes: 1444012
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
  config_hash: cc4058ce900711a5
  model_hash: 442a10b48e406ad6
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
  bytes: 1786718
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
  config_hash: 0447f46e481da692
  model_hash: 442a10b48e406ad6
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
  bytes: 1153192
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
  config_hash: 33dc05786bd87f3b
  model_hash: 442a10b48e406ad6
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
  bytes: 1398816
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
  config_hash: 4d472e07d143982e
  model_hash: 442a10b48e406ad6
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
  bytes: 1715013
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
  config_hash: 1ed9c2ee14ef0d73
  model_hash: 442a10b48e406ad6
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
  bytes: 1174440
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
  config_hash: 864da7a01bb36a73
  model_hash: 442a10b48e406ad6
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
  bytes: 1411049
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
  config_hash: 844fe9e257099428
  model_hash: 442a10b48e406ad6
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
  bytes: 1728255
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
  config_hash: d9d23abbfe9feb6f
  model_hash: 442a10b48e406ad6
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
  bytes: 1181092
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
  config_hash: 65fa717d45139ae0
  model_hash: 442a10b48e406ad6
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
  bytes: 1430538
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
  config_hash: 3708f2ca15da3934
  model_hash: 442a10b48e406ad6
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
  bytes: 1734170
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
  config_hash: 19658c388a9709f8
  model_hash: 442a10b48e406ad6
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
  bytes: 1176613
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
  config_hash: 9edc63a70a9cb6b5
  model_hash: 442a10b48e406ad6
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
  bytes: 1193495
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
  config_hash: 70492c5ca1d6c5a3
  model_hash: 442a10b48e406ad6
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
  bytes: 1181113
