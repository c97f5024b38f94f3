problems:
  - id: a
    start: [0.1, 0.3]
    singular: [0.0553109645, 0.2]
    end: [0, .nan]
