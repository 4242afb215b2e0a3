# Not a run: with the shipped scenarios, examples and studies it reaches every branch of the
# scenario readers, so that the reference (scripts/make_reference.py) gets every key's default and
# range from the readers themselves. It loads (tests/docs check) but is not meant to be run.
name: reference_corpus
model:
  mjcf: ../../mjcf/arm6.xml
  tcp_site: tcp
  ft_site: ft_site
  force_sensor: ft_force
  torque_sensor: ft_torque
duration: 3
environment:   # MuJoCo's Coulomb contact (docs/notes/coulomb-friction.md)
  impratio: 0.01
  noslip_iterations: 10
  condim: 3
initial:
  q: [0, -1.5707963, 1.5707963, -1.5707963, -1.5707963, 0]
phases:
  - controller: joint_pd
    duration: 0.5
    target_q: [0, -1.5707963, 1.5707963, -1.5707963, -1.5707963, 0]
  - controller: move
    duration: 1
    target_q: [0, -1.4, 1.5, -1.6, -1.5707963, 0]
  - controller: move
    duration: 1
    target_pose:
      position: [0.4, 0.1, 0.3]
      orientation: {form: rpy, degrees: true, values: [180, 0, 0]}
      seed: [0, -1.4, 1.5, -1.6, -1.5707963, 0]
  - controller: hold
    duration: 0.5
