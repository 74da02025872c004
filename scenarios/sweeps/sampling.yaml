# A stability map of sampled-data control: the zero-order-hold control period (10 us ... 1 ms,
# log-spaced) against a common scale of K_P and K_D (0.01x, 0.1x, 1x the paper's gains), for each
# scheme of scenarios/paper.yaml. A point is `ok` when the loop settles and `diverged` when the
# simulation stops (docs/scenario.md, "Sampled control": with the paper's gains the hold is
# stable only below about 3e-5 s). 1 s of the task keeps the map quick.
scenario: ../paper.yaml
set:
  - simulation.duration=1.0
  - simulation.output_step=0.01
grid:
  simulation.control_period:
    from: 1.0e-5
    to: 1.0e-3
    num: 5
    spacing: log
  gain_scale:
    values: [0.01, 0.1, 1]
    scale:
      runs.object_space.kp: [20000, 20000, 2000, 0, 0, 0]
      runs.object_space.kd: [15000, 15000, 1500, 5000, 5000, 1250]
      runs.joint_space.kp: [25000, 25000, 25000, 25000, 25000, 25000]
      runs.joint_space.kd: [500, 500, 500, 500, 500, 500]
      runs.object_space_task_spec.kp: [360000, 360000, 36000, 0, 0, 0]
      runs.object_space_task_spec.kd: [5000, 5000, 500, 2500, 2500, 625]
