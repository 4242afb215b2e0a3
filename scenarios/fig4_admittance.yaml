# The seed's Fig. 4 with a users' control law: the example admittance law of
# examples/laws/admittance_law.cc, built as a shared library outside src/ and loaded by name
# (build/laws/libftlab_admittance.so). Same task, same plant, same load as fig4_force.yaml; the
# bounds are this simple design's own measured level (README: "Your own control law").
name: fig4_admittance
description: Seed Fig. 4 force operation under the example admittance law (a users' law library)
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
    law:
      name: admittance
      library: ftlab_admittance     # lib<name>.so in $FTLAB_LAW_PATH or laws/ beside ftlab
      params: {admittance: 0.0025, integral: 300, damping: 200, rotational_damping: 5,
               orientation_stiffness: 500}
    feedback: sensor
    # m/s: the impact spike grows with m_eff * v / tau_c; the PIDs start 20 ms after the touch
    approach: {speed: 0.002, touch_threshold: 1.0, regulate_after: 0.02}
    force:
      magnitude: 20
      direction: {form: rpy, degrees: true, values: [0, 85, 0], axis: a}
      ramp_time: 0.015
    torque: {magnitude: 0}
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
  force_overshoot_pct: {max: 1.0}
  force_steady_state_error_pct: {max: 0.1}
  force_settling_time_s: {max: 0.05}
  force_axis_settling_spread_pct: {max: 50}  # ftlab's ft_pid: 0%
  force_disturbance_peak_N: {max: 11}
  force_recovery_time_s: {max: 0.15}         # ftlab's ft_pid: 0.004 s
  feedback_error_sensor_N: {max: 0.1}
