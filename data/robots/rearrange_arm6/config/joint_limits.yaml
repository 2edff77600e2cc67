# Joint limits for timing (MoveIt's layout: beside the SRDF). Velocities as the URDF's.
joint_limits:
  joint_1: {has_velocity_limits: true, max_velocity: 2.0, has_acceleration_limits: true, max_acceleration: 4.0}
  joint_2: {has_velocity_limits: true, max_velocity: 2.0, has_acceleration_limits: true, max_acceleration: 4.0}
  joint_3: {has_velocity_limits: true, max_velocity: 2.5, has_acceleration_limits: true, max_acceleration: 5.0}
  joint_4: {has_velocity_limits: true, max_velocity: 3.0, has_acceleration_limits: true, max_acceleration: 6.0}
  joint_5: {has_velocity_limits: true, max_velocity: 3.0, has_acceleration_limits: true, max_acceleration: 6.0}
  joint_6: {has_velocity_limits: true, max_velocity: 3.0, has_acceleration_limits: true, max_acceleration: 6.0}
  finger_left_joint: {has_velocity_limits: true, max_velocity: 0.1, has_acceleration_limits: false}
