# Valid: the motion-limit keys (README "Limits"), in defaults and per problem.
defaults:
  joint_acceleration_limit: 100
problems:
  - {id: a, start: [0.1, 0.3], end: [0.0, 0.1], joint_velocity_limit: 2.5}
  - {id: b, start: [0.1, 0.3], singular: [0.0553109645, 0.2], end: [0.0, 0.1], task_speed_limit: 0.5}
