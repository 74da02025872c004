arms:
  - name: "a b"
    links: []
  - name: [x]
    links: {}
runs: {}
object: {type: none}
task: {}
