# Invalid: the dynamics section is missing.
name: test five-bar
geometry:
  a:  {value: 0.2822, precision: 1.0e-5}
  l1: {value: 0.2130, precision: 1.0e-5}
  l2: {value: 0.1888, precision: 1.0e-5}
  l3: {value: 0.1878, precision: 1.0e-5}
  l4: {value: 0.2130, precision: 1.0e-5}
working_mode: elbows-out
# (no dynamics)
# (no dynamics)
# (no dynamics)
# (no dynamics)
# (no dynamics)
# (no dynamics)
# (no dynamics)
# (no dynamics)
control:
  kp: 1150
  kd: 70
  control_rate: 250
  sensing_rate: 1000
  cond_threshold: 30
  torque_limit: 20
  max_cond_b: 10
  coulomb_smoothing: 0.05
