# The paper's task (docs/model.md §5) on two redundant planar arms of four links each: 8 joints
# for the 6 task variables of Eqs. (10)-(14), so the joint reference comes from CLIK
# (minimum-norm damped least squares, seeded from the elbow choice: docs/scenario.md).
# Links are uniform bars of 30 kg/m: mass = 30 ℓ, com = ℓ/2, inertia = m ℓ²/12 about the CoM.
# Same object, modelling error, gains and horizon as scenarios/paper.yaml.

gravity: [0.0, -9.81]

arms:
  - name: arm1
    base: [0.0, 0.0, 0.0]
    elbow: negative
    links:
      - {length: 0.30, com: 0.150, mass: 9.0, inertia: 0.0675,  damping: 1.5}
      - {length: 0.25, com: 0.125, mass: 7.5, inertia: 0.0390625, damping: 1.5}
      - {length: 0.20, com: 0.100, mass: 6.0, inertia: 0.02,    damping: 1.5}
      - {length: 0.15, com: 0.075, mass: 4.5, inertia: 0.0084375, damping: 1.5}
  - name: arm2
    base: [0.6, 0.0, 0.0]
    elbow: positive
    links:
      - {length: 0.30, com: 0.150, mass: 9.0, inertia: 0.0675,  damping: 1.5}
      - {length: 0.25, com: 0.125, mass: 7.5, inertia: 0.0390625, damping: 1.5}
      - {length: 0.20, com: 0.100, mass: 6.0, inertia: 0.02,    damping: 1.5}
      - {length: 0.15, com: 0.075, mass: 4.5, inertia: 0.0084375, damping: 1.5}

object:
  type: elastic
  stiffness: [1.0e5, 1.0e5, 1.0e5]
  length: 0.201
  model_length: 0.200

task:
  absolute_position: {start: [0.3, 0.5], goal: [0.2, 0.4], duration: 2.0}
  relative_distance: 0.2
  inversion: clik

simulation:
  duration: 4.0
  integrator: radau
  tolerance: 1.0e-8
  output_step: 0.001

runs:
  object_space:           {controller: object_space, kp: [20000, 20000, 2000, 0, 0, 0], kd: [15000, 15000, 1500, 5000, 5000, 1250], null_space_kp: 50, null_space_kd: 10}
  joint_space:            {controller: joint_space, kp: [25000, 25000, 25000, 25000, 25000, 25000, 25000, 25000], kd: [500, 500, 500, 500, 500, 500, 500, 500]}
  object_space_task_spec: {controller: object_space_task_spec, kp: [360000, 360000, 36000, 0, 0, 0], kd: [5000, 5000, 500, 2500, 2500, 625], null_space_kp: 50, null_space_kd: 10}
