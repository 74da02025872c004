# Monte Carlo over the arms' inertial parameters: each of the six links' mass and inertia about
# its centre of mass uniform within +-5 % of the paper's value (docs/model.md §2), 200 samples,
# seed 1: the spread of the internal force and of the tracking error over a family of arms.
#
# The draws change the plant's arms only: `set` pins the controllers' model of each arm to the
# paper's values (arms[i].model.links, docs/scenario.md), so each sample is a mass modelling
# error of up to 5 % per link in the controllers' gravity compensation g(q) (docs/sweep.md,
# "Shipped sweeps").
scenario: ../paper.yaml
set:
  - "arms[0].model.links=[{mass: 15, inertia: 0.228}, {mass: 10, inertia: 0.080}, {mass: 5, inertia: 0.019}]"
  - "arms[1].model.links=[{mass: 15, inertia: 0.228}, {mass: 10, inertia: 0.080}, {mass: 5, inertia: 0.019}]"
monte_carlo:
  samples: 200
  seed: 1
  parameters:
    arms[0].links[0].mass: {distribution: uniform, low: 14.25, high: 15.75}
    arms[0].links[1].mass: {distribution: uniform, low: 9.5, high: 10.5}
    arms[0].links[2].mass: {distribution: uniform, low: 4.75, high: 5.25}
    arms[1].links[0].mass: {distribution: uniform, low: 14.25, high: 15.75}
    arms[1].links[1].mass: {distribution: uniform, low: 9.5, high: 10.5}
    arms[1].links[2].mass: {distribution: uniform, low: 4.75, high: 5.25}
    arms[0].links[0].inertia: {distribution: uniform, low: 0.2166, high: 0.2394}
    arms[0].links[1].inertia: {distribution: uniform, low: 0.076, high: 0.084}
    arms[0].links[2].inertia: {distribution: uniform, low: 0.01805, high: 0.01995}
    arms[1].links[0].inertia: {distribution: uniform, low: 0.2166, high: 0.2394}
    arms[1].links[1].inertia: {distribution: uniform, low: 0.076, high: 0.084}
    arms[1].links[2].inertia: {distribution: uniform, low: 0.01805, high: 0.01995}
