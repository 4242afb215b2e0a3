# Figs. 4 and 5 on imperfect plants (issue 13, first cut): the simulated robot differs from the
# controller's model in its payload (the tool's mass +-20%), its joints' dry friction (0, 1 and
# 3 N*m on every joint, the controller's model knowing none) and a measurement delay of one
# controller sample. Judged on the ground-truth contact wrench.
name: robustness
description: >-
  Figs. 4 and 5 with payload errors of -20, 0 and +20%, dry joint friction of 0, 1 and 3 N*m
  on every joint (absent from the controller's model) and a measurement delay of 0 or 1 sample;
  the goals (overshoot <= 0.5%, steady-state error <= 0.1%, settling <= 0.05 s) on the
  ground-truth contact force and torque. Fig. 4's approach tares the sensor in free space (a
  payload error otherwise reads as a touch).
operations:
  - name: force
    scenario: ../scenarios/fig4_force.yaml
    set:
      phases.0.approach.tare: true
    axes:
      - key: plant.tool.mass_error_pct
        label: payload error (%)
        values: [-20, 0, 20]
      - key: plant.joint_friction.coulomb
        label: dry joint friction (N*m)
        values: [0, 1, 3]
      - key: plant.delay.measurement
        label: measurement delay (samples)
        values: [0, 1]
    figures:
      - kind: map
        x: plant.tool.mass_error_pct
        y: plant.joint_friction.coulomb
        by: plant.delay.measurement
        metrics: [contact_force_overshoot_pct, contact_force_steady_state_error_pct,
                  contact_force_settling_time_s]
        title: "Fig. 4 on imperfect plants: ground-truth contact force"
  - name: torque
    scenario: ../scenarios/fig5_torque.yaml
    axes:
      - key: plant.tool.mass_error_pct
        label: payload error (%)
        values: [-20, 0, 20]
      - key: plant.joint_friction.coulomb
        label: dry joint friction (N*m)
        values: [0, 1, 3]
      - key: plant.delay.measurement
        label: measurement delay (samples)
        values: [0, 1]
    figures:
      - kind: map
        x: plant.tool.mass_error_pct
        y: plant.joint_friction.coulomb
        by: plant.delay.measurement
        metrics: [contact_torque_overshoot_pct, contact_torque_steady_state_error_pct,
                  contact_torque_settling_time_s]
        title: "Fig. 5 on imperfect plants: ground-truth contact torque"
claims:
  - statement: Fig. 4 keeps its goals on the contact force on every plant of the grid
    operation: force
    goals:
      contact_force_overshoot_pct: {max: 0.5}
      contact_force_steady_state_error_pct: {max: 0.1}
      contact_force_settling_time_s: {max: 0.05}
  - statement: Fig. 4 keeps its goals without a measurement delay
    operation: force
    where: {plant.delay.measurement: 0}
    goals:
      contact_force_overshoot_pct: {max: 0.5}
      contact_force_steady_state_error_pct: {max: 0.1}
      contact_force_settling_time_s: {max: 0.05}
  - statement: Fig. 5 keeps its goals on the contact torque and force on every plant of the grid
    operation: torque
    goals:
      contact_torque_overshoot_pct: {max: 0.5}
      contact_torque_steady_state_error_pct: {max: 0.1}
      contact_torque_settling_time_s: {max: 0.05}
      contact_force_overshoot_pct: {max: 0.5}
      contact_force_steady_state_error_pct: {max: 0.1}
comparisons:
  - operation: force
    by: plant.delay.measurement
    metrics: [contact_force_overshoot_pct, contact_force_steady_state_error_pct,
              contact_force_settling_time_s, force_overshoot_pct, force_steady_state_error_pct]
  - operation: force
    by: plant.joint_friction.coulomb
    metrics: [contact_force_overshoot_pct, contact_force_steady_state_error_pct,
              contact_force_settling_time_s]
  - operation: torque
    by: plant.delay.measurement
    metrics: [contact_torque_overshoot_pct, contact_torque_steady_state_error_pct,
              contact_torque_settling_time_s]
  - operation: torque
    by: plant.joint_friction.coulomb
    metrics: [contact_torque_overshoot_pct, contact_torque_steady_state_error_pct,
              contact_torque_settling_time_s]
