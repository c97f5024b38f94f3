# Valid: the required keys and every motion limit (README "Limits"), one joint .inf.
name: minimal five-bar
geometry:
  a:  {value: 0.25}
  l1: {value: 0.20}
  l2: {value: 0.18}
  l3: {value: 0.18}
  l4: {value: 0.20}
working_mode: --
dynamics:
  m3:  {value: 0.3}
  zz1: {value: 0.01}
  zz2: {value: 0.01}
  fs1: {value: 0}
  fs2: {value: 0}
  fv1: {value: 0}
  fv2: {value: 0}
limits:
  joint_velocity: [3.0, .inf]
  joint_acceleration: [50, 60]
  joint_range: [[-0.5, 3.5], [-.inf, .inf]]
  task_speed: 1.5
