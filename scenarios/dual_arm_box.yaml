# Two Franka Panda arms (robots/panda.urdf) carry a 3 kg box 0.3 m up while turning it 30° about
# a horizontal axis in 3 s, then hold it for 2 s. Each hand holds the top of the box through a
# compliant grasp (a 6-D spring-damper, docs/model.md §3.2); the controllers believe each grasp
# frame 2 mm farther out than it is. Keys and units: docs/scenario.md ("Spatial scenarios").

space: spatial
gravity: [0.0, 0.0, -9.81]

arms:
  - name: left
    urdf: ../robots/panda.urdf
    tip: panda_link8
    seed: [0.01, -0.33, -0.01, -2.65, 0.0, 2.32, 0.0]   # the branch of the inverse kinematics
  - name: right
    urdf: ../robots/panda.urdf
    tip: panda_link8
    base: {xyz: [1.0, 0.0, 0.0], rpy: [0.0, 0.0, 3.141592653589793]}   # facing the left arm
    seed: [0.01, -0.33, -0.01, -2.65, 0.0, 2.32, 0.0]

object:
  type: rigid
  mass: 3.0
  com: [0.0, 0.0, 0.0]
  inertia: [0.0125, 0.025, 0.0325, 0.0, 0.0, 0.0]   # a 0.3 × 0.2 × 0.1 m box about its centre
  grasps:                                           # each hand's frame on the box, at rest
    - {xyz: [-0.1, 0.0, 0.05], rpy: [3.141592653589793, 0.0, 0.0]}
    - {xyz: [0.1, 0.0, 0.05], rpy: [3.141592653589793, 0.0, 3.141592653589793]}
  grasp_stiffness: [5000, 5000, 5000, 100, 100, 100]
  grasp_damping: [50, 50, 50, 2, 2, 2]
  model:                                            # what the controllers believe
    grasps:
      - {xyz: [-0.102, 0.0, 0.05], rpy: [3.141592653589793, 0.0, 0.0]}
      - {xyz: [0.102, 0.0, 0.05], rpy: [3.141592653589793, 0.0, 3.141592653589793]}

task:
  object:
    start: {xyz: [0.5, 0.0, 0.3]}
    waypoints:
      - {xyz: [0.5, 0.0, 0.6], rpy: [0.0, 0.5235987755982988, 0.0], duration: 3.0}

simulation:
  duration: 5.0
  integrator: radau
  tolerance: 1.0e-8
  output_step: 0.001

runs:
  object_space:           {controller: object_space, kp: [3000, 3000, 3000, 300, 300, 300, 800, 800, 800, 80, 80, 80], kd: [400, 400, 400, 40, 40, 40, 100, 100, 100, 10, 10, 10]}
  joint_space:            {controller: joint_space, kp: [400, 400, 400, 400, 400, 400, 400, 400, 400, 400, 400, 400, 400, 400], kd: [40, 40, 40, 40, 40, 40, 40, 40, 40, 40, 40, 40, 40, 40]}
  object_space_task_spec: {controller: object_space_task_spec, kp: [3000, 3000, 3000, 300, 300, 300, 800, 800, 800, 80, 80, 80], kd: [400, 400, 400, 40, 40, 40, 100, 100, 100, 10, 10, 10]}
