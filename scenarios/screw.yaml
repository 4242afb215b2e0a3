# Screwing: a torque operation with rotation. The tool is engaged with the nut on the workpiece
# top (the weld "nut_seat", engaged at the start: a point contact's torsional friction cannot
# carry the torque). It presses 15 N along its approach axis a (down) and turns the nut with
# T_p = 2 N*m about a against the hinge's friction torque (1 N*m) and damping (0.5 N*m*s/rad),
# so the nut turns at about 2 rad/s. After one full turn of the tool (screw.angle, measured by the
# controller from its own orientation) the torque ramps to 0 (the nut turns on a little meanwhile). As in Fig. 5, loads hit while it
# turns: Torque_L at the flange, then Force_L at the TCP.
name: screw
description: Turn the nut one full turn with 2 N*m while pressing 15 N; torque and force loads while it turns
model:
  mjcf: ../mjcf/arm6.xml
  tcp_site: tcp
  ft_site: ft_site
  force_sensor: ft_force
  torque_sensor: ft_torque
physics:
  timestep: 0.0005
  controller_period: 0.001
duration: 5.0
drives:
  model: dc_motor
fixture: nut_seat
initial:
  pose:
    position: [0.65, -0.15, 0.463]   # the tip on the nut's top (z = 0.462)
    orientation: {form: rpy, degrees: true, values: [180, 0, -85]}   # down; wrist_3 at -29.6 deg: the turn and the release end inside its +2 pi limit
    seed_deg: [-25, -62, 37, -65, -90, 0]
phases:
  - name: screw
    controller: force_torque
    feedback: sensor
    force:
      magnitude: 15
      direction: [0, 0, -1]
      ramp_time: 0.05
    torque:
      magnitude: 2
      direction: [0, 0, -1]   # about a: clockwise seen from above (a right-hand thread in)
      ramp_time: 0.5          # s, on and off: the nut is a damper behind stiction (README)
    screw: {angle: 360, joint: nut_hinge}
    gains:
      force: {ki: 1200}
      torque: {ki: 1200}
      translational_damping: 200
      rotational_damping: 2
loads:
  - name: Torque_L
    torque: [0, 0.5, 0]
    site: flange
    start: 0.8
    duration: 0.3
  - name: Force_L
    force: [5, 0, 0]
    start: 1.8
    duration: 0.3
render:
  fps: 30
expect:   # issue 12's screwing goals
  screw_turns: {min: 1}
  screw_torque_error_rms_pct: {max: 1}
  screw_force_error_rms_pct: {max: 2}
  torque_overshoot_pct: {max: 0.5}
  torque_disturbance_peak_Nm: {max: 0.5}   # |Torque_L| = 0.5 N*m, as in Fig. 5
