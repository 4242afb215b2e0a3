# Hold a pose against gravity with a joint-space PD (+ gravity/Coriolis feed-forward), then take a
# 20 N push on the tool at t = 0.5 s for 0.2 s. Exercises load -> run -> outputs -> expect.
name: hold
description: Joint PD holds the home pose against gravity and a 20 N push on the tool
model:
  mjcf: ../mjcf/arm6.xml
  tcp_site: tcp
  ft_site: ft_site
  force_sensor: ft_force
  torque_sensor: ft_torque
physics:
  timestep: 0.001          # s
  controller_period: 0.002 # s (500 Hz), zero-order hold between samples
duration: 1.5              # s
initial:
  q_deg: [0, -90, 90, -90, -90, 0]   # elbow up, tool pointing down
phases:
  - name: hold
    controller: joint_pd
    kp: [3000, 3000, 3000, 300, 300, 300]   # N*m/rad
    kd: [150, 150, 100, 10, 10, 5]          # N*m*s/rad
    bias_compensation: true
loads:
  - name: push
    force: [0, 20, 0]      # N, world frame, at the TCP
    frame: world
    start: 0.5             # s
    duration: 0.2          # s
    rise_time: 0.0
outputs:
  log_decimation: 1
expect:
  joint_error_final_rad: {max: 1.0e-3}
  tcp_disturbance_peak_m: {max: 8.0e-3}
  tool_weight_error_N: {max: 0.05}
