# Tool poses stated in orientation forms and solved by the Ceres IK: the seed's start pose in RPY,
# its contact pose RPY(0, 85, 0) given as (o, a) vectors (o = y, a = (sin 85, 0, cos 85)) and
# solved with the seed's 9x1 (o, a) residual, Jacobian-free. A joint PD moves between them.
name: pose_targets
description: RPY and (o,a) pose targets through the Ceres IK; joint PD moves between them
model:
  mjcf: ../mjcf/arm6.xml
  tcp_site: tcp
  ft_site: ft_site
  force_sensor: ft_force
  torque_sensor: ft_torque
physics:
  timestep: 0.001
  controller_period: 0.002
  max_joint_speed: 15.0    # rad/s: a joint-PD step (no planned move) swings wrist 2 at 12.9 rad/s, 4x UR's pi
duration: 2.5
initial:
  pose:
    position: [0.35, 0.25, 0.55]           # m, base frame
    orientation: {form: rpy, degrees: true, values: [45, 45, 45]}
    seed_deg: [30, -100, 110, -50, 60, 0]  # picks the elbow-up branch
phases:
  - name: hold_start
    controller: joint_pd
    duration: 0.3
    kp: [3000, 3000, 3000, 300, 300, 300]
    kd: [300, 300, 200, 20, 20, 10]
  - name: to_contact_pose
    controller: joint_pd
    kp: [3000, 3000, 3000, 300, 300, 300]
    kd: [300, 300, 200, 20, 20, 10]
    target_pose:
      position: [0.5, 0.0, 0.35]           # 5 cm in front of the workpiece face
      orientation: {form: oa, values: [0, 1, 0, 0.9961946981, 0, 0.0871557427]}
      ik: {residual: oa, mode: jacobian-free}
expect:
  position_error_final_m: {max: 1.0e-4}
  orientation_error_final_rad: {max: 1.0e-3}
