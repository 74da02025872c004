# The case study of scenarios/paper.yaml through the spatial path: the paper's 3R arms as URDF
# (robots/paper_3r.urdf), moving in the x-y plane of space, the elastic object as a 6-D spring
# (docs/model.md §3.1), the task as an object trajectory in SE(3) inverted arm by arm. Its
# internal wrench h_r (f_x, f_y, m_z) equals the planar run's to 1e-6 N (tests/io/
# test_spatial_scenario.cpp). Keys and units: docs/scenario.md ("Spatial scenarios").

space: spatial
gravity: [0.0, -9.81, 0.0]          # the paper's vertical is y

arms:
  - name: arm1
    urdf: ../robots/paper_3r.urdf
    tip: tip
    seed: [2.2, -1.6, -0.6]         # q_12 < 0: the paper's elbow of arm 1
  - name: arm2
    urdf: ../robots/paper_3r.urdf
    tip: tip
    base: {xyz: [0.6, 0.0, 0.0]}
    seed: [0.9, 1.6, 0.6]           # q_22 > 0

object:
  type: elastic
  stiffness: [1.0e5, 1.0e5, 1.0e5, 1.0e5, 1.0e5, 1.0e5]   # the paper's k in every direction
  length: 0.201                     # actual rest distance between the contacts [m]
  model_length: 0.200               # what the controllers assume [m]

task:
  object:
    start: {xyz: [0.3, 0.5, 0.0]}
    waypoints:
      - {xyz: [0.2, 0.4, 0.0], duration: 2.0}

simulation:
  duration: 4.0
  integrator: radau
  step: 1.0e-5
  tolerance: 1.0e-8
  output_step: 0.001

# Gains as in scenarios/paper.yaml, each planar (x, y, phi) triple spread over (x, y, z, about x,
# about y, about z); the out-of-plane entries act on directions the arms cannot move in.
runs:
  object_space:           {controller: object_space, kp: [20000, 20000, 0, 0, 0, 2000, 0, 0, 0, 0, 0, 0], kd: [15000, 15000, 0, 0, 0, 1500, 5000, 5000, 0, 0, 0, 1250]}
  joint_space:            {controller: joint_space, kp: [25000, 25000, 25000, 25000, 25000, 25000], kd: [500, 500, 500, 500, 500, 500]}
  object_space_task_spec: {controller: object_space_task_spec, kp: [360000, 360000, 0, 0, 0, 36000, 0, 0, 0, 0, 0, 0], kd: [5000, 5000, 0, 0, 0, 500, 2500, 2500, 0, 0, 0, 625]}
