# Force control with motion on the top face: press 15 N straight down, then follow 4 cm along -x,
# a quarter circle of 3 cm radius turning left (counter-clockwise seen from above) and 2 cm along
# -y at 2 cm/s, the tool turning with the path's tangent about the vertical; Coulomb friction,
# mu = 0.5, as on follow_line.
name: follow_arc
description: Press the top face with 15 N while following a line, an arc and a line at 2 cm/s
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
duration: 5.0
drives:
  model: dc_motor
initial:
  pose:
    position: [0.68, 0.1, 0.4505]    # 0.5 mm above the top face (z = 0.45)
    orientation: {form: rpy, degrees: true, values: [180, 0, 0]}   # tool pointing down
    seed_deg: [-13, -74, 54, -70, -90, -103]
phases:
  - name: follow_arc
    controller: force_torque
    feedback: sensor
    approach: {speed: 0.002, touch_threshold: 1.0, regulate_after: 0.02}
    force:
      magnitude: 15
      direction: [0, 0, -1]
      ramp_time: 0.015
    torque: {magnitude: 0}
    gains:
      force: {ki: 1405}   # as tuned on Fig. 4: ftlab tune scenarios/fig4_force.yaml --loop force
      torque: {ki: 0}
      translational_damping: 200
      rotational_damping: 5
      orientation_stiffness: 500
    motion:
      path:
        - line: [-0.04, 0, 0]
        - arc: {center: [0, -0.03, 0], angle: 90}
        - line: [0, -0.02, 0]
      speed: 0.02
      acceleration: 0.2
      start_after: 0.1
      orientation: turn
render:
  fps: 30
