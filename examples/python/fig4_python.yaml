# The seed's Fig. 4 with a control law written in Python: the PI force law of
# examples/python/pi_force_law.py, registered with ftlab.register_law and named here without a
# `library:`. Same task, plant and load as scenarios/fig4_force.yaml; run it from Python
# (README: "Python"): the ftlab command line does not know the law.
name: fig4_python
description: Seed Fig. 4 force operation under a Python PI force law
model:
  mjcf: ../../mjcf/arm6.xml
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
      name: py_pi_force          # registered by examples/python/pi_force_law.py
      params: {k_p: 0, k_i: 800, damping: 200, rotational_damping: 5, orientation_stiffness: 500}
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
  force_overshoot_pct: {max: 1.0}            # measured 0.44 (ftlab's ft_pid: 0.075)
  force_steady_state_error_pct: {max: 0.1}   # measured 0.0098
  force_settling_time_s: {max: 0.05}         # measured 0.021
  force_axis_settling_spread_pct: {max: 50}  # measured 29 (ft_pid: 0: its reference model)
  force_disturbance_peak_N: {max: 11}
  force_recovery_time_s: {max: 0.15}         # measured 0.004
  feedback_error_sensor_N: {max: 0.1}
