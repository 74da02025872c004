# Two Franka Panda arms (robots/panda.urdf) carry a 3 kg box 0.3 m up while turning it 30° about
# a horizontal axis in 3 s, then hold it for 2 s. Each hand holds the top of the box through a
# compliant grasp (a 6-D spring-damper, docs/model.md §3.2); the controllers believe each grasp
# frame 2 mm farther out than it is. The controllers run at 1 kHz (zero-order hold, as a real
# arm's torque interface) and the joints saturate at the URDF's effort limits. The three schemes
# run without and with the feed-forward of the box's modelled weight (docs/model.md §6.2).
# Keys and units: docs/scenario.md ("Spatial scenarios").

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
  control_period: 0.001             # 1 kHz
  torque_limits: true               # clamp at <limit effort> (87 N m shoulder/elbow, 12 N m wrist)

# Gains stable at 1 kHz: the wrist joints have little inertia (a few 1e-3 kg m²), so their
# damping stays below about I / T (joint space) and the orientation gains are small. Each Panda
# has one joint more than the task needs: schemes 1 and 3 hold that self-motion with the
# null-space term (null_space_kp [N m/rad], null_space_kd [N m s/rad], docs/model.md §6.1).
runs:
  object_space:           {controller: object_space, kp: &kp_o [3000, 3000, 3000, 150, 150, 150, 800, 800, 800, 40, 40, 40], kd: &kd_o [400, 400, 400, 8, 8, 8, 100, 100, 100, 3, 3, 3], null_space_kp: 20, null_space_kd: 5}
  joint_space:            {controller: joint_space, kp: &kp_j [400, 400, 400, 400, 150, 100, 40, 400, 400, 400, 400, 150, 100, 40], kd: &kd_j [40, 40, 40, 40, 10, 5, 2, 40, 40, 40, 40, 10, 5, 2]}
  object_space_task_spec: {controller: object_space_task_spec, kp: *kp_o, kd: *kd_o, null_space_kp: 20, null_space_kd: 5}
  object_space_ff:           {controller: object_space, kp: *kp_o, kd: *kd_o, null_space_kp: 20, null_space_kd: 5, weight_feedforward: true}
  joint_space_ff:            {controller: joint_space, kp: *kp_j, kd: *kd_j, weight_feedforward: true}
  object_space_task_spec_ff: {controller: object_space_task_spec, kp: *kp_o, kd: *kd_o, null_space_kp: 20, null_space_kd: 5, weight_feedforward: true}
