# The seed's Fig. 4: a force contact operation. The tool, in the contact pose RPY(0, 85, 0) 5 mm
# in front of the workpiece face, approaches along its approach axis a, detects the touch, and
# holds F_p = 20 N along a (inclined 5 deg to the face normal, inside the friction cone) with
# sensor feedback. Force_L hits the robot's flange (above the FT sensor, so the sensor sees its
# effect) at t_L = 0.05 s after contact.
name: fig4_force
description: Seed Fig. 4 - force operation on the workpiece face, Force_L at t_L = 0.05 s
model:
  mjcf: ../mjcf/arm6.xml
  tcp_site: tcp
  ft_site: ft_site
  force_sensor: ft_force
  torque_sensor: ft_torque
physics:
  timestep: 0.0005
  controller_period: 0.001
duration: 1.8
drives:
  model: dc_motor
initial:
  pose:
    position: [0.548, 0.0, 0.30]     # 2 mm before the face
    orientation: {form: rpy, degrees: true, values: [0, 85, 0]}
    seed_deg: [-25, -99, 130, -37, 64, -88]
phases:
  - name: force_operation
    controller: force_torque
    feedback: sensor
    # m/s: the impact spike grows with m_eff * v / tau_c; the PIDs start 20 ms after the touch
    approach: {speed: 0.002, touch_threshold: 1.0, regulate_after: 0.02}
    force:
      magnitude: 20
      direction: {form: rpy, degrees: true, values: [0, 85, 0], axis: a}
      ramp_time: 0.015
    torque: {magnitude: 0}
    gains:
      force: {ki: 800}
      torque: {ki: 0}      # a point contact cannot hold torque about the TCP: orientation hold
      translational_damping: 200
      rotational_damping: 5
      orientation_stiffness: 500   # N*m/rad; with 5 N*m*s/rad: a 10 ms rotational mode
loads:
  - name: Force_L
    force: [10, 0, -10]
    site: flange
    relative_to: touch
    start: 0.05
    duration: 0.3
render:
  fps: 30
  slow_motion: 2
expect:
  force_overshoot_pct: {max: 0.5}
  force_steady_state_error_pct: {max: 0.1}
  force_settling_time_s: {max: 0.05}
  force_axis_settling_spread_pct: {max: 10}
  force_disturbance_peak_N: {max: 11}       # |Force_L| = 14.1 N
  force_recovery_time_s: {max: 0.03}
  feedback_error_computed_N: {max: 12}      # biased by Force_L on the arm (README)
  feedback_error_sensor_N: {max: 0.1}
