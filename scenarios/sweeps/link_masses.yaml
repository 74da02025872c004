# Monte Carlo over the link masses: each of the six links' mass uniform within +-10 % of the
# paper's value, 64 samples, seed 1.
#
# NOTE: a scenario has one set of arms, shared by the plant and the controllers' model
# (Scenario::controller_model() takes the plant's arms), so these draws change the arms the
# controllers believe in (their gravity compensation g(q)) together with the actual arms. It
# is a study of the schemes over a family of arms, not of a mass modelling error; the scenario
# cannot express "the plant varies, the controllers' model does not" until the plant/model
# split of docs/design.md ("What is still to come", step 1) lands. The object is the only part
# with separate actual and modelled parameters (object.length vs object.model_length).
scenario: ../paper.yaml
monte_carlo:
  samples: 64
  seed: 1
  parameters:
    arms[0].links[0].mass: {distribution: uniform, low: 13.5, high: 16.5}
    arms[0].links[1].mass: {distribution: uniform, low: 9, high: 11}
    arms[0].links[2].mass: {distribution: uniform, low: 4.5, high: 5.5}
    arms[1].links[0].mass: {distribution: uniform, low: 13.5, high: 16.5}
    arms[1].links[1].mass: {distribution: uniform, low: 9, high: 11}
    arms[1].links[2].mass: {distribution: uniform, low: 4.5, high: 5.5}
