# A move after a contact operation: follow_line's 20 N along its 10 cm line at 2 cm/s, a lift-off
# (0.2 s after the line's end the force ramps to 0 over 0.2 s, then the tool backs 1 cm out
# along the normal at 1 cm/s), then a Cartesian move 5 cm out from the face and a hold. Where the
# force phase leaves the arm is known only when it has happened (the touch's place, the slip, the
# lift-off), so the run plans the move again at its start from the joints it sees; the plan made
# at load (from the previous target, here the initial pose) checks only that the target is
# reachable. Planned from the initial pose instead, the move's reference jumps 10 cm back along
# the line at its first sample and the tool is driven into the face (FT sensor overload, 2850 N).
name: follow_line_then_move
description: follow_line, lift-off, then a move away planned from where the lift-off left the arm
model:
  mjcf: ../../mjcf/arm6.xml
  tcp_site: tcp
  ft_site: ft_site
  force_sensor: ft_force
  torque_sensor: ft_torque
physics:
  timestep: 0.0005
  controller_period: 0.001
environment:
  friction: 0.5
  friction_model: coulomb   # sticks below mu F_n, slides at mu F_n (as follow_line)
duration: 10.5
drives:
  model: dc_motor
initial:
  pose:
    position: [0.5495, -0.05, 0.30]   # 0.5 mm before the face (x = 0.55)
    orientation: {form: rpy, degrees: true, values: [0, 85, 0]}
    seed_deg: [-25, -99, 130, -37, 64, -88]
phases:
  - name: follow_line
    controller: force_torque
    duration: 7.5
    feedback: sensor
    approach: {speed: 0.002, touch_threshold: 1.0, regulate_after: 0.02}
    force:
      magnitude: 20
      direction: {form: rpy, degrees: true, values: [0, 85, 0], axis: a}
      # The landing on the sticking face: with a ramp of 15 ms the push that sinks the tool into
      # the contact shows 1.5x in the force's share along the face (the friction holds it).
      ramp_time: 0.1
    torque: {magnitude: 0}
    gains:
      force: {ki: 1405}   # as tuned on Fig. 4: ftlab tune scenarios/fig4_force.yaml --loop force
      torque: {ki: 0}
      translational_damping: 200
      rotational_damping: 5
      orientation_stiffness: 500
    motion:
      path:
        - line: [0, 0.10, 0]
      speed: 0.02
      acceleration: 0.2
      start_after: 0.25   # once the force is held
    lift_off: {after: 0.2, ramp_time: 0.2, speed: 0.01, distance: 0.01}
  - name: move_away
    controller: move
    duration: 2.5
    path: cartesian
    target_pose:
      position: [0.50, 0.05, 0.30]   # 5 cm out from the face, back to the line's middle
      orientation: {form: rpy, degrees: true, values: [0, 85, 0]}
    limits: {linear_velocity: 0.1, linear_acceleration: 0.5}
    gains: {bandwidth: 40}
  - name: hold
    controller: hold
    gains: {bandwidth: 40}
render:
  fps: 30
expect:
  motion_path_error_max_m: {max: 0.0001}
  motion_contact_lost_s: {max: 0}
  lift_off_clearance_m: {min: 0.0095, max: 0.0115}
  position_error_final_m: {max: 0.0001}
  contour_error_max_m: {max: 0.0001}      # the move, against its straight line from where it started
