# The case study of
#   P. Chiacchio, S. Chiaverini, B. Siciliano, "Cooperative Control Schemes for Multiple Robot
#   Manipulator Systems", 1992,
# as coop models it in docs/model.md (the section numbers below are that page's).
# Two 3R planar arms hold an elastic object that is 1 mm longer than the controllers assume;
# the three runs are the paper's schemes 1-3 (docs/model.md §6). Keys and units: docs/scenario.md.
#
# The same case study with the arms loaded from robots/paper_3r.urdf instead of `links:`: it
# gives the same h_r (tests/io/test_scenario_urdf.cpp). Keys: docs/scenario.md, "URDF arms".

gravity: [0.0, -9.81]               # m/s^2, world frame (docs/model.md §1)

arms:                               # docs/model.md §2
  - name: arm1
    elbow: negative                 # q_12 < 0 (docs/model.md §5)
    urdf: ../robots/paper_3r.urdf   # relative to this file; the paper's arm (docs/model.md §2)
    tip: tip                        # the hand link
  - name: arm2
    base: {xyz: [0.6, 0.0, 0.0], rpy: [0.0, 0.0, 0.0]}   # where the URDF's base link sits
    elbow: positive                 # q_22 > 0 (docs/model.md §5)
    urdf: ../robots/paper_3r.urdf
    tip: tip

object:                             # docs/model.md §3
  type: elastic
  stiffness: [1.0e5, 1.0e5, 1.0e5]  # k_x, k_y [N/m], k_phi [N m/rad]
  length: 0.201                     # actual rest distance between the contacts (plant) [m]
  model_length: 0.200               # what the controllers assume [m]

task:                               # docs/model.md §5
  absolute_position: {start: [0.3, 0.5], goal: [0.2, 0.4], duration: 2.0}   # m, m, s
  absolute_orientation: 0.0         # phi_a bar [rad]
  relative_distance: 0.2            # p_r bar [m]
  grasp_angles: [0.0, 0.0]          # phi_r1 bar, phi_r2 bar [rad]
  inversion: closed_form

simulation:                         # docs/model.md §6-§7
  duration: 4.0                     # s: 2 s of motion, 2 s of settling
  integrator: radau                 # implicit Radau IIA: the closed loop is stiff (docs/performance.md)
  step: 1.0e-5                      # s: initial step
  tolerance: 1.0e-8                 # relative and absolute
  output_step: 0.001                # s
  control_period: 0.0               # 0 = continuous control

runs:                               # docs/model.md §6
  object_space:           {controller: object_space, kp: [20000, 20000, 2000, 0, 0, 0], kd: [15000, 15000, 1500, 5000, 5000, 1250]}
  joint_space:            {controller: joint_space, kp: [25000, 25000, 25000, 25000, 25000, 25000], kd: [500, 500, 500, 500, 500, 500]}
  object_space_task_spec: {controller: object_space_task_spec, kp: [360000, 360000, 36000, 0, 0, 0], kd: [5000, 5000, 500, 2500, 2500, 625]}
