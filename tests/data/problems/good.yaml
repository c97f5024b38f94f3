# Two problems with file-wide defaults and a per-problem override.
format: fivebar-problems
defaults:
  duration: 1.2
  t_cross: 0.6
  rate: 500
problems:
  - id: example
    start: [0.1, 0.3]
    singular: [0.0553109645, 0.2]
    end: [0, 0.1]
    duration: 1.0
    t_cross: 0.5
  - id: second-one.b
    start: [0.1, 0.3]
    singular: auto
    end: [0, 0.1]
    criterion: reciprocal
    vanish: 1
    degree: 9
    rest_acceleration: false
    snap: true
