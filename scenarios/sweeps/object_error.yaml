# The paper's finding as a curve (docs/sweep.md): the actual object length L varies from
# 0.197 m to 0.203 m in 13 steps while the controllers keep assuming 0.200 m
# (object.model_length). Scheme 2 (joint_space) keeps an internal-force bias at steady state
# that grows linearly with L - L_model; schemes 1 and 3 (object_space, object_space_task_spec)
# bring h_r back to zero at every length. 13 points x 3 runs.
scenario: ../paper.yaml
grid:
  object.length: {from: 0.197, to: 0.203, num: 13}   # m
