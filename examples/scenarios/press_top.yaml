# A user's own operation: press the workpiece's top face with 15 N, tool pointing down, and push
# the tool sideways (+y) with 5 N at the TCP 50 ms after the touch. Friction (0.8 x 15 N = 12 N)
# holds the push: the sensor hardly sees it, the contact does (F_contact_t in timeseries.csv).
name: press_top
description: Press the top face with 15 N while a 5 N side load pushes the tool
model:
  mjcf: ../../mjcf/arm6.xml
  tcp_site: tcp
  ft_site: ft_site
  force_sensor: ft_force
  torque_sensor: ft_torque
physics:
  timestep: 0.0005
  controller_period: 0.001
duration: 0.8
drives:
  model: dc_motor
initial:
  pose:
    position: [0.68, 0.1, 0.4505]     # 0.5 mm above the top face (z = 0.45)
    orientation: {form: rpy, degrees: true, values: [180, 0, 0]}   # tool pointing down
    seed_deg: [-13, -74, 54, -70, -90, -103]
phases:
  - name: press
    controller: force_torque
    feedback: sensor
    approach: {speed: 0.002, touch_threshold: 1.0, regulate_after: 0.02}
    force:
      magnitude: 15
      direction: [0, 0, -1]
      ramp_time: 0.015
    torque: {magnitude: 0}
    gains:
      force: {ki: 800}
      torque: {ki: 0}
      translational_damping: 200
      rotational_damping: 5
      orientation_stiffness: 500
loads:
  - name: side_push
    force: [0, 5, 0]
    site: tcp
    relative_to: touch
    start: 0.05
    duration: 0.2
    rise_time: 0.01
render:
  fps: 30
  slow_motion: 2
