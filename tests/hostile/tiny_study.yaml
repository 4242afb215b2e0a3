# The smallest study, for tests/hostile: Fig. 5 for 0.3 s with both feedback paths (2 variants).
name: tiny
operations:
  - name: torque
    scenario: ../../scenarios/fig5_torque.yaml
    set:
      duration: 0.3
    axes:
      - key: phases.0.feedback
        values: [sensor, computed]
claims:
  - statement: the torque settles with the sensor
    operation: torque
    where: {phases.0.feedback: sensor}
    goals:
      contact_torque_overshoot_pct: {max: 100}
