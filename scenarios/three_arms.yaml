# Three UR5e arms (robots/ur5e.urdf), their bases 0.9 m from the centre 120° apart, each facing it,
# hold a 2 kg equilateral triangular plate (side 0.433 m, 1 cm thick) by its corners and lift it
# 0.2 m in 2 s, then hold it for 1 s. Each hand holds a corner through a compliant grasp
# (docs/model.md §3.2); the controllers believe the grasps 2 mm farther out from the centre. The
# internal wrenches h_r1 and h_r2 are arm_b's and arm_c's stick wrenches minus the mean of the
# three; every arm's own is h_int_<arm>_…, and squeeze_<arm> its tension along the line to the
# centre (docs/model.md §8).
# Keys and units: docs/scenario.md ("Spatial scenarios").

space: spatial
gravity: [0.0, 0.0, -9.81]

arms:
  - name: arm_a
    urdf: ../robots/ur5e.urdf
    tip: tool0
    base: {xyz: [0.9, 0.0, 0.0], rpy: [0.0, 0.0, 3.141592653589793]}
    seed: [0.21, -1.99, -1.54, -1.19, 1.57, 1.78]
  - name: arm_b
    urdf: ../robots/ur5e.urdf
    tip: tool0
    base: {xyz: [-0.4499999999999998, 0.7794228634059949, 0.0], rpy: [0.0, 0.0, 5.235987755982988]}
    seed: [0.21, -1.99, -1.54, -1.19, 1.57, 1.78]
  - name: arm_c
    urdf: ../robots/ur5e.urdf
    tip: tool0
    base: {xyz: [-0.4499999999999998, -0.7794228634059949, 0.0], rpy: [0.0, 0.0, 7.330382858376184]}
    seed: [0.21, -1.99, -1.54, -1.19, 1.57, 1.78]

object:
  type: rigid
  mass: 2.0
  com: [0.0, 0.0, 0.0]
  # thin triangle of side a = 0.433 m: I_z = m a²/12, I_x = I_y = m a²/24 + m t²/12
  inertia: [0.0156417, 0.0156417, 0.03125, 0.0, 0.0, 0.0]
  grasps:                         # each hand on a corner, pointing down, 5 mm above the centre plane
    - {xyz: [0.25, 0.0, 0.005], rpy: [3.141592653589793, 0.0, 0.0]}
    - {xyz: [-0.12499999999999994, 0.21650635094610968, 0.005], rpy: [3.141592653589793, 0.0, 2.094395102393195]}
    - {xyz: [-0.12499999999999994, -0.21650635094610968, 0.005], rpy: [3.141592653589793, 0.0, 4.188790204786391]}
  grasp_stiffness: [5000, 5000, 5000, 100, 100, 100]
  grasp_damping: [50, 50, 50, 2, 2, 2]
  model:
    grasps:
      - {xyz: [0.252, 0.0, 0.005], rpy: [3.141592653589793, 0.0, 0.0]}
      - {xyz: [-0.12599999999999995, 0.21823840175367856, 0.005], rpy: [3.141592653589793, 0.0, 2.094395102393195]}
      - {xyz: [-0.12599999999999995, -0.21823840175367856, 0.005], rpy: [3.141592653589793, 0.0, 4.188790204786391]}

task:
  object:
    start: {xyz: [0.0, 0.0, 0.3]}
    waypoints:
      - {xyz: [0.0, 0.0, 0.5], duration: 2.0}

simulation:
  duration: 3.0
  integrator: radau
  tolerance: 1.0e-8
  output_step: 0.001
  torque_limits: true

# Object-space gains: 6 per block, (x, y, z, about x, y, z) of the absolute pose, then of each
# relative pose.
runs:
  object_space:           {controller: object_space, kp: &kp_o [3000, 3000, 3000, 300, 300, 300, 800, 800, 800, 80, 80, 80, 800, 800, 800, 80, 80, 80], kd: &kd_o [400, 400, 400, 40, 40, 40, 100, 100, 100, 10, 10, 10, 100, 100, 100, 10, 10, 10]}
  joint_space:            {controller: joint_space, kp: [400, 400, 400, 400, 400, 400, 400, 400, 400, 400, 400, 400, 400, 400, 400, 400, 400, 400], kd: [40, 40, 40, 40, 40, 40, 40, 40, 40, 40, 40, 40, 40, 40, 40, 40, 40, 40]}
  object_space_task_spec: {controller: object_space_task_spec, kp: *kp_o, kd: *kd_o}
