# Example problem file for fivebar-plan --batch (README "Problem files"). SI units.
format: fivebar-problems
defaults:
  duration: 1.0
problems:
  - id: example                      # the bundled example crossing
    start: [0.1, 0.3]
    singular: [0.0553109645, 0.2]
    end: [0, 0.1]
    t_cross: 0.5
  - id: paper-point-snapped          # the paper's singular point, 0.15 mm off the locus, snapped
    start: [0.1, 0.3]
    singular: [0.05475, 0.2]
    end: [0, 0.1]
    snap: true
  - id: early-crossing-rest          # earlier crossing, zero acceleration at both ends
    start: [0.1, 0.3]
    singular: [0.0553109645, 0.2]
    end: [0, 0.1]
    t_cross: 0.4
    duration: 1.2
    rest_acceleration: true
  - id: torque-optimal               # the optimiser instead of the closed form (issue 5)
    start: [0.1, 0.3]
    singular: [0.0553109645, 0.2]
    end: [0, 0.1]
    optimize: torque
    solver: nlopt
  - id: auto-crossing-point          # crossing point chosen along the locus by the optimiser
    start: [0.1, 0.3]
    singular: auto
    end: [0, 0.1]
    optimize: peak
    solver: nlopt
  - id: two-aspect-cycle             # a chain of two crossings (docs/chains.md): into the inner oval and out
    start: [0.1, 0.3]
    singular: [[0.0553109645, 0.2], [0, -0.028738366462]]   # path order
    via: [[0, 0.1]]                  # one stop between each two crossings
    end: [0, -0.1]
    duration: 2                      # the whole chain (without it, the defaults' 1 s)
