# The seed's Fig. 3: position the tool from RPY(45, 45, 45) into the contact pose RPY(0, 85, 0)
# (5 deg from the RPY singularity) 1 mm in front of the workpiece face, through a pre-contact
# approach pose 5 cm back along the tool's approach axis; then hold still (C mode) while a 20 N
# load acts at t_L = 0.05 s after arrival, with the seed's ikine-FT prediction J^T F_L logged
# beside the measured joint load torques.
#
# Control: six DC-motor torque drives (PI current loops, 2000 rad/s, 10 kHz) under digital PID
# joint regulators at Ts = 1 ms with inverse-dynamics feed-forward, tuned to a triple pole at
# -40 rad/s for every joint: identical error dynamics per joint, hence per X/Y/Z axis, and load
# responses that return without crossing zero (no overshoot). Straight-line Cartesian programs
# share one quintic s(t) across X, Y, Z and the orientation.
name: fig3_positioning
description: Seed Fig. 3 - positioning from RPY(45,45,45) into the contact pose RPY(0,85,0)
model:
  mjcf: ../mjcf/arm6.xml
  tcp_site: tcp
  ft_site: ft_site
  force_sensor: ft_force
  torque_sensor: ft_torque
physics:
  timestep: 0.0005           # s
  controller_period: 0.001   # s (1 kHz)
duration: 6.0
drives:
  model: dc_motor
  motors: ur5e
  current_bandwidth: 2000    # rad/s
  current_loop_period: 1.0e-4
initial:
  pose:
    position: [0.35, 0.25, 0.55]
    orientation: {form: rpy, degrees: true, values: [45, 45, 45]}
    seed_deg: [30, -100, 110, -50, 60, 0]
phases:
  - name: to_approach_pose
    controller: move
    duration: 3.5
    path: cartesian
    profile: quintic
    target_pose: &contact_pose
      position: [0.549, 0.0, 0.30]     # 1 mm in front of the face at x = 0.55
      orientation: {form: rpy, degrees: true, values: [0, 85, 0]}
    approach_distance: 0.05
    limits: {linear_velocity: 0.25, linear_acceleration: 1.0, angular_velocity: 1.0,
             angular_acceleration: 4.0, joint_velocity: [2, 2, 2, 3, 3, 3],
             joint_acceleration: [8, 8, 8, 12, 12, 12]}
    gains: {bandwidth: 40}
  - name: into_contact_pose
    controller: move
    duration: 1.3
    path: cartesian
    target_pose: *contact_pose
    limits: {linear_velocity: 0.1, linear_acceleration: 0.5}
    gains: {bandwidth: 40}
  - name: contact_hold
    controller: hold
    gains: {bandwidth: 40}
loads:
  - name: Force_L
    force: [0, 0, -20]       # N, world frame, at the TCP
    start: 4.85              # t_L = 0.05 s after the contact hold begins
    duration: 0.5
render:
  camera: {lookat: [0.4, 0.1, 0.35], distance: 1.6, azimuth: 120, elevation: -20}
  fps: 30
expect:
  position_error_final_m: {max: 1.0e-4}
  orientation_error_final_rad: {max: 1.0e-3}
  position_overshoot_pct: {max: 0.5}
  settling_spread_xyz_pct: {max: 10}
  joint_overshoot_pct: {max: 0.5}
  contour_error_max_m: {max: 1.0e-4}
  ikine_ft_error_Nm: {max: 0.5}
