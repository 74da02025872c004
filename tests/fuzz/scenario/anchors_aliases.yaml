gravity: &g [0.0, -9.81]
arms:
  - &a1
    name: arm1
    base: [0.0, 0.0, 0.0]
    elbow: negative
    links: &links
      - &l1 {length: 0.4, com: 0.2, mass: 15, inertia: 0.228, damping: 1.5}
      - {length: 0.3, com: 0.15, mass: 10, inertia: 0.080, damping: 1.5}
      - {length: 0.2, com: 0.1, mass: 5, inertia: 0.019, damping: 1.5}
  - {<<: *a1, name: arm2}
  - *a1
object: {type: none}
task: {absolute_position: {start: *g, goal: *g, duration: 2.0}, relative_distance: 0.2}
runs: {g: {controller: gravity, kp: *links}}
