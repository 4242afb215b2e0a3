# Not a study to run: it reaches the study readers' branches the shipped studies do not (see
# corpus_scenario.yaml).
name: reference_corpus
operations:
  - name: hold
    scenario: ../../scenarios/hold.yaml
    axes:
      - key: phases.0.bias_compensation
        values: [true, false]
claims:
  - statement: the hold keeps its joints
    operation: hold
    goals:
      joint_error_final_rad: {min: 0, max: 1.0e-3}
