# A 2-D grid of gain scales for the three schemes of scenarios/paper.yaml: K_P and K_D of every
# run multiplied by kp_scale and kd_scale (0.25x ... 4x the paper's gains, log-spaced).
# 5 x 5 points x 3 runs; the sampling of docs/sweep.md ("scale axes").
scenario: ../paper.yaml
grid:
  kp_scale:
    from: 0.25
    to: 4
    num: 5
    spacing: log
    scale:
      runs.object_space.kp: [20000, 20000, 2000, 0, 0, 0]
      runs.joint_space.kp: [25000, 25000, 25000, 25000, 25000, 25000]
      runs.object_space_task_spec.kp: [360000, 360000, 36000, 0, 0, 0]
  kd_scale:
    from: 0.25
    to: 4
    num: 5
    spacing: log
    scale:
      runs.object_space.kd: [15000, 15000, 1500, 5000, 5000, 1250]
      runs.joint_space.kd: [500, 500, 500, 500, 500, 500]
      runs.object_space_task_spec.kd: [5000, 5000, 500, 2500, 2500, 625]
