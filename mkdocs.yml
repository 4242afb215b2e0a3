# The manual: `mkdocs build --strict` (Debian's mkdocs + mkdocs-material, installed by
# scripts/setup.sh) writes the site to build/site; `mkdocs serve` shows it while editing.
site_name: ftlab
site_description: A robot force-torque testbed on MuJoCo
docs_dir: docs
site_dir: build/site
strict: true
theme:
  name: material
  features:
    - navigation.sections
    - navigation.top
    - search.highlight
markdown_extensions:
  - admonition
  - tables
  - toc:
      permalink: true
nav:
  - Home: index.md
  - Tutorial:
      - Your first scenario: tutorial/first-scenario.md
      - A force operation: tutorial/force-operation.md
      - Your own control law: tutorial/own-law.md
  - How-to:
      - Your own robot model: howto/own-robot.md
      - Sweeps on many cores and on Slurm: howto/sweeps-slurm.md
      - A study: howto/study.md
      - Regression in CI: howto/regression.md
  - Guide:
      - Commands in practice: guide/commands.md
      - Scenario files: guide/scenario-files.md
      - Shipped scenarios: guide/shipped-scenarios.md
      - Orientation and inverse kinematics: guide/orientation-ik.md
      - Force-torque control: guide/force-torque.md
      - Force control with motion: guide/motion.md
      - The compliance baseline: guide/baseline.md
      - Imperfect plants: guide/plants.md
      - Automatic tuning: guide/tuning.md
      - Video, frames and plots: guide/video.md
      - Outputs: guide/outputs.md
      - Hostile input, faults and interrupts: guide/hardening.md
      - Python: guide/python.md
  - Reference:
      - Scenario keys: reference/scenario.md
      - Study keys: reference/study.md
      - Metrics: reference/metrics.md
      - Commands: reference/commands.md
  - Metric definitions: metrics.md
  - The seed paper's method: method.md
  - Architecture: architecture.md
  - Contributing: contributing.md
  - Notes:
      - notes/index.md
      - notes/coulomb-friction.md
      - notes/phase-kinds-as-units.md
      - notes/one-law-system-and-commands.md
      - notes/operations-as-parts.md
      - notes/baseline-what-it-took.md
      - notes/motion-move-after-lift-off.md
      - notes/render-speed.md
      - notes/run-loop-and-memory.md
