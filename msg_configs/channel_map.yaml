# Generated once by hand-written script; edit freely, keep it valid (thor_twin.channels.load_channel_map checks it).
description: 'Channel map: ISO-MME code <-> topic <-> message field, SI unit, SAE J211 polarity, CFC class for post-processing,
  sensor frame and location. Groups: input (rig input: sled), daq (what the lab DAQ records), kinematics (film /
  derived), internal (model-only sensors). Topics carry raw (filter class 0) values; CFC filtering happens at rating,
  as in a lab.'
sources:
  codes: ISO/TS 13499 (ISO-MME) channel code structure; THOR test-object code TH
  cfc: SAE J211-1 (Dec 2014) Appendix channel class recommendations; 'assumed' where J211 gives none
channels:
- code: 10SLED000000ACX0
  name: sled_accel_x
  topic: /sled/accel
  msg_type: geometry_msgs/msg/AccelStamped
  field: linear.x
  unit: m/s^2
  cfc: 60
  polarity: +x forward (SAE J211)
  frame: sled_j211
  location: sled carriage
  sensor: accelerometer
  group: input
  notes: 'SAE J211-1 channel class recommendation: vehicle structure / sled, CFC 60'
- code: 10SLED000000ACZ0
  name: sled_accel_z
  topic: /sled/accel
  msg_type: geometry_msgs/msg/AccelStamped
  field: linear.z
  unit: m/s^2
  cfc: 60
  polarity: +z down (SAE J211)
  frame: sled_j211
  location: sled carriage
  sensor: accelerometer
  group: input
  notes: 'SAE J211-1 channel class recommendation: vehicle structure / sled, CFC 60'
- code: 11HEAD0000THACX0
  name: head_cg_accel_x
  topic: /thor/head/imu
  msg_type: sensor_msgs/msg/Imu
  field: linear_acceleration.x
  unit: m/s^2
  cfc: 1000
  polarity: +x forward (SAE J211)
  frame: thor_head
  location: head CG accelerometer array
  sensor: accelerometer
  group: daq
  notes: 'SAE J211-1 channel class recommendation: head acceleration CFC 1000'
- code: 11HEAD0000THACZ0
  name: head_cg_accel_z
  topic: /thor/head/imu
  msg_type: sensor_msgs/msg/Imu
  field: linear_acceleration.z
  unit: m/s^2
  cfc: 1000
  polarity: +z down (SAE J211)
  frame: thor_head
  location: head CG accelerometer array
  sensor: accelerometer
  group: daq
  notes: 'SAE J211-1 channel class recommendation: head acceleration CFC 1000'
- code: 11HEAD0000THAVY0
  name: head_angular_velocity_y
  topic: /thor/head/imu
  msg_type: sensor_msgs/msg/Imu
  field: angular_velocity.y
  unit: rad/s
  cfc: 180
  polarity: +y right, right-hand rule (SAE J211)
  frame: thor_head
  location: head angular rate sensor
  sensor: angular_rate_sensor
  group: daq
  notes: assumed CFC 180 (J211 gives none for angular rate; CFC 60 is used for BrIC)
- code: 11HEAD0000THAAY0
  name: head_angular_accel_y
  topic: /thor/head/angular_accel
  msg_type: geometry_msgs/msg/AccelStamped
  field: angular.y
  unit: rad/s^2
  cfc: 180
  polarity: +y right, right-hand rule (SAE J211)
  frame: thor_head
  location: head CG (from angular rate)
  sensor: derived
  group: kinematics
  notes: derived from the angular rate sensor, as NBDL reports it
- code: 11HEAD0000THDSX0
  name: head_cg_disp_x
  topic: /thor/head/displacement
  msg_type: geometry_msgs/msg/Vector3Stamped
  field: vector.x
  unit: m
  cfc: 60
  polarity: +x forward (SAE J211), in the sled frame from the initial position
  frame: sled_j211
  location: head CG (photo target)
  sensor: film
  group: kinematics
- code: 11HEAD0000THDSZ0
  name: head_cg_disp_z
  topic: /thor/head/displacement
  msg_type: geometry_msgs/msg/Vector3Stamped
  field: vector.z
  unit: m
  cfc: 60
  polarity: +z down (SAE J211), in the sled frame from the initial position
  frame: sled_j211
  location: head CG (photo target)
  sensor: film
  group: kinematics
- code: 11HEAD0000THANY0
  name: head_pitch
  topic: /thor/joints
  msg_type: sensor_msgs/msg/JointState
  field: position[head_pitch]
  unit: rad
  cfc: 60
  polarity: right-hand rule about +y (SAE J211), + extension (chin up), flexion negative
  frame: sled_j211
  location: head
  sensor: film
  group: kinematics
- code: 11NECKUP00THFOX0
  name: neck_upper_load_cell_fx
  topic: /thor/neck_upper/wrench
  msg_type: geometry_msgs/msg/WrenchStamped
  field: force.x
  unit: N
  cfc: 1000
  polarity: '+x: head rearward on neck (SAE J211 shear)'
  frame: thor_neck_upper_load_cell
  location: upper neck load cell
  sensor: load_cell
  group: daq
  notes: 'SAE J211-1 channel class recommendation: neck force CFC 1000'
- code: 11NECKUP00THFOZ0
  name: neck_upper_load_cell_fz
  topic: /thor/neck_upper/wrench
  msg_type: geometry_msgs/msg/WrenchStamped
  field: force.z
  unit: N
  cfc: 1000
  polarity: '+z: tension (SAE J211)'
  frame: thor_neck_upper_load_cell
  location: upper neck load cell
  sensor: load_cell
  group: daq
  notes: 'SAE J211-1 channel class recommendation: neck force CFC 1000'
- code: 11NECKUP00THMOY0
  name: neck_upper_load_cell_my
  topic: /thor/neck_upper/wrench
  msg_type: geometry_msgs/msg/WrenchStamped
  field: torque.y
  unit: N*m
  cfc: 600
  polarity: '+y: flexion (SAE J211)'
  frame: thor_neck_upper_load_cell
  location: upper neck load cell
  sensor: load_cell
  group: daq
  notes: 'SAE J211-1 channel class recommendation: neck moment CFC 600'
- code: 11NECKLO00THFOX0
  name: neck_lower_load_cell_fx
  topic: /thor/neck_lower/wrench
  msg_type: geometry_msgs/msg/WrenchStamped
  field: force.x
  unit: N
  cfc: 1000
  polarity: '+x: head rearward on neck (SAE J211 shear)'
  frame: thor_neck_lower_load_cell
  location: lower neck load cell
  sensor: load_cell
  group: daq
  notes: 'SAE J211-1 channel class recommendation: neck force CFC 1000'
- code: 11NECKLO00THFOZ0
  name: neck_lower_load_cell_fz
  topic: /thor/neck_lower/wrench
  msg_type: geometry_msgs/msg/WrenchStamped
  field: force.z
  unit: N
  cfc: 1000
  polarity: '+z: tension (SAE J211)'
  frame: thor_neck_lower_load_cell
  location: lower neck load cell
  sensor: load_cell
  group: daq
  notes: 'SAE J211-1 channel class recommendation: neck force CFC 1000'
- code: 11NECKLO00THMOY0
  name: neck_lower_load_cell_my
  topic: /thor/neck_lower/wrench
  msg_type: geometry_msgs/msg/WrenchStamped
  field: torque.y
  unit: N*m
  cfc: 600
  polarity: '+y: flexion (SAE J211)'
  frame: thor_neck_lower_load_cell
  location: lower neck load cell
  sensor: load_cell
  group: daq
  notes: 'SAE J211-1 channel class recommendation: neck moment CFC 600'
- code: 11NECKUP00THANY0
  name: oc_joint_rotation
  topic: /thor/joints
  msg_type: sensor_msgs/msg/JointState
  field: position[oc_joint]
  unit: rad
  cfc: 180
  polarity: right-hand rule about +y (SAE J211), + extension, flexion negative
  frame: thor_head
  location: occipital condyle joint rotation potentiometer
  sensor: angular_sensor
  group: internal
- code: 11SPIN0100THACX0
  name: t1_accel_x
  topic: /thor/t1/accel
  msg_type: geometry_msgs/msg/AccelStamped
  field: linear.x
  unit: m/s^2
  cfc: 180
  polarity: +x forward (SAE J211)
  frame: thor_t1
  location: T1 accelerometer
  sensor: accelerometer
  group: daq
  notes: 'SAE J211-1 channel class recommendation: spine acceleration CFC 180'
- code: 11SPIN0100THACZ0
  name: t1_accel_z
  topic: /thor/t1/accel
  msg_type: geometry_msgs/msg/AccelStamped
  field: linear.z
  unit: m/s^2
  cfc: 180
  polarity: +z down (SAE J211)
  frame: thor_t1
  location: T1 accelerometer
  sensor: accelerometer
  group: daq
  notes: 'SAE J211-1 channel class recommendation: spine acceleration CFC 180'
- code: 11SPIN1200THACX0
  name: t12_accel_x
  topic: /thor/t12/accel
  msg_type: geometry_msgs/msg/AccelStamped
  field: linear.x
  unit: m/s^2
  cfc: 180
  polarity: +x forward (SAE J211)
  frame: thor_t12
  location: T12 accelerometer
  sensor: accelerometer
  group: daq
  notes: 'SAE J211-1 channel class recommendation: spine acceleration CFC 180'
- code: 11SPIN1200THACZ0
  name: t12_accel_z
  topic: /thor/t12/accel
  msg_type: geometry_msgs/msg/AccelStamped
  field: linear.z
  unit: m/s^2
  cfc: 180
  polarity: +z down (SAE J211)
  frame: thor_t12
  location: T12 accelerometer
  sensor: accelerometer
  group: daq
  notes: 'SAE J211-1 channel class recommendation: spine acceleration CFC 180'
- code: 11SPIN0100THDSX0
  name: t1_disp_x
  topic: /thor/t1/displacement
  msg_type: geometry_msgs/msg/Vector3Stamped
  field: vector.x
  unit: m
  cfc: 60
  polarity: +x forward (SAE J211), in the sled frame from the initial position
  frame: sled_j211
  location: T1 (photo target)
  sensor: film
  group: kinematics
- code: 11SPIN0100THDSZ0
  name: t1_disp_z
  topic: /thor/t1/displacement
  msg_type: geometry_msgs/msg/Vector3Stamped
  field: vector.z
  unit: m
  cfc: 60
  polarity: +z down (SAE J211), in the sled frame from the initial position
  frame: sled_j211
  location: T1 (photo target)
  sensor: film
  group: kinematics
- code: 11SPIN0100THANY0
  name: t1_pitch
  topic: /thor/joints
  msg_type: sensor_msgs/msg/JointState
  field: position[t1_pitch]
  unit: rad
  cfc: 60
  polarity: right-hand rule about +y (SAE J211), + rearward pitch (extension), flexion negative
  frame: sled_j211
  location: T1
  sensor: film
  group: kinematics
- code: 11CHST0000THACX0
  name: chest_accel_x
  topic: /thor/chest/accel
  msg_type: geometry_msgs/msg/AccelStamped
  field: linear.x
  unit: m/s^2
  cfc: 180
  polarity: +x forward (SAE J211)
  frame: thor_chest
  location: mid-sternum accelerometer
  sensor: accelerometer
  group: daq
  notes: 'SAE J211-1 channel class recommendation: chest acceleration CFC 180; the study also applies CFC 60 on
    the chest'
- code: 11CHST0000THACZ0
  name: chest_accel_z
  topic: /thor/chest/accel
  msg_type: geometry_msgs/msg/AccelStamped
  field: linear.z
  unit: m/s^2
  cfc: 180
  polarity: +z down (SAE J211)
  frame: thor_chest
  location: mid-sternum accelerometer
  sensor: accelerometer
  group: daq
  notes: 'SAE J211-1 channel class recommendation: chest acceleration CFC 180'
- code: 11CHST0000THDSX0
  name: chest_deflection_x
  topic: /thor/chest/deflection
  msg_type: geometry_msgs/msg/Vector3Stamped
  field: vector.x
  unit: m
  cfc: 180
  polarity: '- compression (sternum towards spine)'
  frame: thor_chest
  location: mid-sternum deflection (IR-TRACC)
  sensor: deflection
  group: daq
  notes: 'SAE J211-1 channel class recommendation: chest deflection CFC 180'
- code: 11LUSP0000THFOX0
  name: lumbar_load_cell_fox
  topic: /thor/lumbar/wrench
  msg_type: geometry_msgs/msg/WrenchStamped
  field: force.x
  unit: N
  cfc: 600
  polarity: +x shear (SAE J211)
  frame: thor_lumbar_load_cell
  location: lumbar load cell (below T12 / UFJ)
  sensor: load_cell
  group: daq
  notes: 'SAE J211-1 channel class recommendation: lumbar load CFC 600'
- code: 11LUSP0000THFOZ0
  name: lumbar_load_cell_foz
  topic: /thor/lumbar/wrench
  msg_type: geometry_msgs/msg/WrenchStamped
  field: force.z
  unit: N
  cfc: 600
  polarity: '+z: tension, - compression (SAE J211)'
  frame: thor_lumbar_load_cell
  location: lumbar load cell (below T12 / UFJ)
  sensor: load_cell
  group: daq
  notes: 'SAE J211-1 channel class recommendation: lumbar load CFC 600'
- code: 11LUSP0000THMOY0
  name: lumbar_load_cell_moy
  topic: /thor/lumbar/wrench
  msg_type: geometry_msgs/msg/WrenchStamped
  field: torque.y
  unit: N*m
  cfc: 600
  polarity: '+y: flexion (SAE J211)'
  frame: thor_lumbar_load_cell
  location: lumbar load cell (below T12 / UFJ)
  sensor: load_cell
  group: daq
  notes: 'SAE J211-1 channel class recommendation: lumbar load CFC 600'
- code: 11PELV0000THACX0
  name: pelvis_accel_x
  topic: /thor/pelvis/accel
  msg_type: geometry_msgs/msg/AccelStamped
  field: linear.x
  unit: m/s^2
  cfc: 1000
  polarity: +x forward (SAE J211)
  frame: thor_pelvis
  location: pelvis accelerometer
  sensor: accelerometer
  group: daq
  notes: 'SAE J211-1 channel class recommendation: pelvis acceleration CFC 1000'
- code: 11PELV0000THACZ0
  name: pelvis_accel_z
  topic: /thor/pelvis/accel
  msg_type: geometry_msgs/msg/AccelStamped
  field: linear.z
  unit: m/s^2
  cfc: 1000
  polarity: +z down (SAE J211)
  frame: thor_pelvis
  location: pelvis accelerometer
  sensor: accelerometer
  group: daq
  notes: 'SAE J211-1 channel class recommendation: pelvis acceleration CFC 1000'
- code: 11NECKSF00THFOZ0
  name: neck_spring_front_force
  topic: /thor/tension
  msg_type: sensor_msgs/msg/JointState
  field: effort[neck_spring_front]
  unit: N
  cfc: 600
  polarity: + tension
  frame: thor_neck
  location: front neck cable spring
  sensor: load_cell
  group: internal
  notes: assumed CFC 600
- code: 11NECKSR00THFOZ0
  name: neck_spring_rear_force
  topic: /thor/tension
  msg_type: sensor_msgs/msg/JointState
  field: effort[neck_spring_rear]
  unit: N
  cfc: 600
  polarity: + tension
  frame: thor_neck
  location: rear neck cable spring
  sensor: load_cell
  group: internal
  notes: assumed CFC 600
- code: 11SEBE0000B3FO00
  name: belt_shoulder_force
  topic: /thor/tension
  msg_type: sensor_msgs/msg/JointState
  field: effort[belt_shoulder]
  unit: N
  cfc: 60
  polarity: + tension
  frame: harness
  location: shoulder straps (both)
  sensor: belt_load_cell
  group: daq
  notes: 'SAE J211-1 channel class recommendation: belt restraint CFC 60'
- code: 11SEBE0000B6FO00
  name: belt_lap_force
  topic: /thor/tension
  msg_type: sensor_msgs/msg/JointState
  field: effort[belt_lap]
  unit: N
  cfc: 60
  polarity: + tension
  frame: harness
  location: lap belt (both sides)
  sensor: belt_load_cell
  group: daq
  notes: 'SAE J211-1 channel class recommendation: belt restraint CFC 60'
- code: 11SEBE0000B7FO00
  name: belt_crotch_force
  topic: /thor/tension
  msg_type: sensor_msgs/msg/JointState
  field: effort[belt_crotch]
  unit: N
  cfc: 60
  polarity: + tension
  frame: harness
  location: negative-g (crotch) strap
  sensor: belt_load_cell
  group: daq
  notes: 'SAE J211-1 channel class recommendation: belt restraint CFC 60'
