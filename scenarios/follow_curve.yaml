# Force control with motion on a curved surface: the tool presses the dome (a sphere of radius
# 0.15 m standing out of the workpiece face, mjcf/arm6.xml) with 20 N and follows its horizontal
# great circle for 8 cm at 2 cm/s, mu = 0.5. The controller is not told the geometry: it estimates
# the normal from the sensed force with the friction removed (motion.surface: sensed), presses
# along it, and turns the path's tangent and the tool with it (the normal turns 31 deg). The
# friction is Coulomb, as on follow_line.
name: follow_curve
description: Hold 20 N on the dome while following 8 cm of its curve at 2 cm/s, normal from the sensed force
model:
  mjcf: ../mjcf/arm6.xml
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
duration: 6.0
drives:
  model: dc_motor
initial:
  pose:
    position: [0.4995, 0.15, 0.20]   # 0.5 mm before the dome's apex (x = 0.50)
    orientation: {form: oa, values: [0, 1, 0, 1, 0, 0]}   # approach axis a = +x, the apex's inward normal
    seed_deg: [3, -89, 136, -47, 93, -90]
phases:
  - name: follow_curve
    controller: force_torque
    feedback: sensor
    approach: {speed: 0.002, touch_threshold: 1.0, regulate_after: 0.02}
    force:
      magnitude: 20
      direction: [1, 0, 0]   # the approach, and the first estimate of the inward normal
      ramp_time: 0.1   # the landing on the Coulomb contact's softer start (as follow_line)
    torque: {magnitude: 0}
    gains:
      force: {ki: 1405}   # as tuned on Fig. 4: ftlab tune scenarios/fig4_force.yaml --loop force
      torque: {ki: 0}
      # The along-path mode of the position loop (3.5 Hz: ~41 kg of the arm there, K/w^2) has no
      # damping from a Coulomb friction, and the sensed-normal loop takes some away: at 200 it
      # grows on the dome (decays by 0.31 a period on the face); 1000 damps it by 0.17 a period.
      translational_damping: 1000
      rotational_damping: 5
      orientation_stiffness: 500
    motion:
      path:
        - line: [0, 0.08, 0]   # planned in the plane tangent at the touch; wrapped onto the surface
      speed: 0.02
      acceleration: 0.2
      start_after: 0.25   # once the force is held
      surface: sensed
render:
  fps: 30
expect:   # issue 12's curved-surface goals at 2 cm/s
  motion_force_error_rms_pct: {max: 2}
  motion_contact_lost_s: {max: 0}
  motion_orientation_error_max_rad: {max: 0.0175}   # 1 deg
  motion_normal_angle_max_rad: {max: 0.0175}        # the force axis within 1 deg of the true normal
  motion_path_error_max_m: {max: 0.0001}            # as on the face
  contact_motion_force_error_rms_pct: {max: 2}     # the same goal on the ground truth
  contact_motion_normal_force_error_rms_pct: {max: 2}
