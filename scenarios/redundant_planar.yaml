# The paper's case study on two redundant planar arms of four links each (the arms of
# scenarios/redundant_4link.yaml), with the task given in object space (docs/scenario.md
# "Object-space scenarios"): each arm's 4 joints track its hand's 3-D reference, and the one
# remaining degree of freedom of each arm follows a secondary objective in the null space of its
# Jacobian (docs/model.md §5.4): here the gradient of its manipulability √det(J Jᵀ).
#   coop run scenarios/redundant_planar.yaml                                        # objective on
#   coop run scenarios/redundant_planar.yaml --set task.inversion.objective=none    # off
# Schemes 2 and 3 track that joint reference; scheme 1 (object space) does not use it, and holds
# each arm's self-motion with the posture term of docs/model.md §6.1 instead.
# Same object, modelling error and horizon as scenarios/paper.yaml; the gains are the paper's.

gravity: [0.0, -9.81]

arms:
  - name: arm1
    base: [0.0, 0.0, 0.0]
    seed: [2.56, -1.72, 0.0, -0.84]   # rad: the elbow of the paper's arm 1 (q_12 < 0)
    links:
      - {length: 0.30, com: 0.150, mass: 9.0, inertia: 0.0675,  damping: 1.5}
      - {length: 0.25, com: 0.125, mass: 7.5, inertia: 0.0390625, damping: 1.5}
      - {length: 0.20, com: 0.100, mass: 6.0, inertia: 0.02,    damping: 1.5}
      - {length: 0.15, com: 0.075, mass: 4.5, inertia: 0.0084375, damping: 1.5}
  - name: arm2
    base: [0.6, 0.0, 0.0]
    seed: [0.58, 1.72, 0.0, 0.84]     # q_22 > 0
    links:
      - {length: 0.30, com: 0.150, mass: 9.0, inertia: 0.0675,  damping: 1.5}
      - {length: 0.25, com: 0.125, mass: 7.5, inertia: 0.0390625, damping: 1.5}
      - {length: 0.20, com: 0.100, mass: 6.0, inertia: 0.02,    damping: 1.5}
      - {length: 0.15, com: 0.075, mass: 4.5, inertia: 0.0084375, damping: 1.5}

object:
  type: elastic
  stiffness: [1.0e5, 1.0e5, 1.0e5]  # k_x, k_y [N/m], k_phi [N m/rad]
  length: 0.201                     # actual rest distance between the contacts [m]
  model_length: 0.200               # what the controllers assume [m]

task:
  object:                           # the object frame: midway between the hands, x from arm1 to arm2
    start: {xy: [0.3, 0.5]}
    waypoints:
      - {xy: [0.2, 0.4], duration: 2.0}
  inversion:
    objective: manipulability       # none | manipulability | joint_centring
    objective_gain: 0.5

simulation:
  duration: 4.0
  integrator: radau
  tolerance: 1.0e-8
  output_step: 0.001

runs:
  object_space:           {controller: object_space, kp: [20000, 20000, 2000, 0, 0, 0], kd: [15000, 15000, 1500, 5000, 5000, 1250], null_space_kp: 50, null_space_kd: 10}
  joint_space:            {controller: joint_space, kp: [25000, 25000, 25000, 25000, 25000, 25000, 25000, 25000], kd: [500, 500, 500, 500, 500, 500, 500, 500]}
  object_space_task_spec: {controller: object_space_task_spec, kp: [360000, 360000, 36000, 0, 0, 0], kd: [5000, 5000, 500, 2500, 2500, 625], null_space_kp: 50, null_space_kd: 10}
