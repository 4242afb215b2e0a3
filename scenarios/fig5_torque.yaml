# The seed's Fig. 5: a torque contact operation. The tool tip is seated in the socket fixture on
# the workpiece top (the weld "socket_seat", engaged at the start), which can react any force
# and torque. F_p = 10 N presses into the socket and T_p = 2 N*m is applied about the approach
# axis a of the frame RPY(30, 45, 0), both stepped at the start; Torque_L hits the flange
# (above the sensor) at t_L = 0.05 s. Force and torque loops share one design (feed-forward +
# integral on the reference-model error), so their dynamics are identical.
name: fig5_torque
description: Seed Fig. 5 - torque operation in the socket fixture, Torque_L at t_L = 0.05 s
model:
  mjcf: ../mjcf/arm6.xml
  tcp_site: tcp
  ft_site: ft_site
  force_sensor: ft_force
  torque_sensor: ft_torque
physics:
  timestep: 0.0005
  controller_period: 0.001
duration: 0.3
drives:
  model: dc_motor
fixture: socket_seat
initial:
  pose:
    position: [0.6, 0.0, 0.47]
    orientation: {form: rpy, degrees: true, values: [180, 0, 0]}   # tool pointing down
    seed_deg: [-13, -74, 54, -70, -90, -103]
phases:
  - name: torque_operation
    controller: force_torque
    feedback: sensor
    force:
      magnitude: 10
      direction: [0, 0, -1]
    torque:
      magnitude: 2
      direction: {form: rpy, degrees: true, values: [30, 45, 0], axis: a}
    gains:
      force: {ki: 1200}     # 1/s: chosen by the contact-stiffness sweep (README)
      torque: {ki: 1200}
      translational_damping: 200
      rotational_damping: 5
loads:
  - name: Torque_L
    torque: [0, 0.5, 0]
    site: flange
    relative_to: touch       # contact from the start: t_L counts from the phase start
    start: 0.05
    duration: 0.15
render:
  fps: 30
  slow_motion: 4
expect:
  force_overshoot_pct: {max: 0.5}
  torque_overshoot_pct: {max: 0.5}
  force_steady_state_error_pct: {max: 0.1}
  torque_steady_state_error_pct: {max: 0.1}
  force_settling_time_s: {max: 0.05}
  torque_settling_time_s: {max: 0.05}
  force_axis_settling_spread_pct: {max: 10}
  torque_axis_settling_spread_pct: {max: 10}
  force_torque_settling_ratio: {min: 0.9, max: 1.1}
  torque_disturbance_peak_Nm: {max: 0.5}    # |Torque_L| = 0.5 N*m
  torque_recovery_time_s: {max: 0.03}
