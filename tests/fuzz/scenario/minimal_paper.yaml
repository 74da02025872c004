gravity: [0.0, -9.81]
arms:
  - name: arm1
    base: [0.0, 0.0, 0.0]
    elbow: negative
    links:
      - {length: 0.4, com: 0.2,  mass: 15, inertia: 0.228, damping: 1.5}
      - {length: 0.3, com: 0.15, mass: 10, inertia: 0.080, damping: 1.5}
      - {length: 0.2, com: 0.1,  mass: 5,  inertia: 0.019, damping: 1.5}
  - name: arm2
    base: [0.6, 0.0, 0.0]
    elbow: positive
    links:
      - {length: 0.4, com: 0.2,  mass: 15, inertia: 0.228, damping: 1.5}
      - {length: 0.3, com: 0.15, mass: 10, inertia: 0.080, damping: 1.5}
      - {length: 0.2, com: 0.1,  mass: 5,  inertia: 0.019, damping: 1.5}
object:
  type: elastic
  stiffness: [1.0e5, 1.0e5, 1.0e5]
  length: 0.201
  model_length: 0.200
task:
  absolute_position: {start: [0.3, 0.5], goal: [0.2, 0.4], duration: 2.0}
  absolute_orientation: 0.0
  relative_distance: 0.2
  grasp_angles: [0.0, 0.0]
  inversion: closed_form
simulation:
  duration: 4.0
  integrator: adaptive
  step: 1.0e-5
  tolerance: 1.0e-8
  output_step: 0.001
  control_period: 0.0
runs:
  object_space:           {controller: object_space, kp: [20000, 20000, 2000, 0, 0, 0], kd: [15000, 15000, 1500, 5000, 5000, 1250]}
  joint_space:            {controller: joint_space, kp: [25000, 25000, 25000, 25000, 25000, 25000], kd: [500, 500, 500, 500, 500, 500]}
  object_space_task_spec: {controller: object_space_task_spec, kp: [360000, 360000, 36000, 0, 0, 0], kd: [5000, 5000, 500, 2500, 2500, 625]}
