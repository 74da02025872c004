# Monte Carlo over the arms' inertial parameters: each of the six links' mass and inertia about
# its centre of mass uniform within +-5 % of the paper's value (docs/model.md §2), 200 samples,
# seed 1: the spread of the internal force and of the tracking error over a family of arms.
#
# The draws change the arms of both the plant and the controllers' model (their gravity
# compensation g(q)): Scenario::plant and Scenario::model are two SystemModels, but a scenario
# file has one set of arms for both, so this is a study of the schemes over a family of arms, not
# of a mass modelling error (docs/sweep.md, "Shipped sweeps").
scenario: ../paper.yaml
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
