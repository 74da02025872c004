arms:
  - name: a1
    links: [{length: 1, com: 0.5, mass: 1, inertia: 1}]
  - name: a2
    links: [{length: 1, com: 0.5, mass: 1, inertia: 1}]
  - name: a3
    links: [{length: 1, com: 0.5, mass: 1, inertia: 1}]
  - name: a4
    links: [{length: 1, com: 0.5, mass: 1, inertia: 1}]
  - name: a5
    links: [{length: 1, com: 0.5, mass: 1, inertia: 1}]
  - name: a6
    links: [{length: 1, com: 0.5, mass: 1, inertia: 1}]
  - name: a7
    links: [{length: 1, com: 0.5, mass: 1, inertia: 1}]
  - name: a8
    links: [{length: 1, com: 0.5, mass: 1, inertia: 1}]
  - name: a9
    links: [{length: 1, com: 0.5, mass: 1, inertia: 1}]
  - name: a10
    links: [{length: 1, com: 0.5, mass: 1, inertia: 1}]
