# Invalid: control has an unknown key ki.
name: test five-bar
geometry:
  a:  {value: 0.2822, precision: 1.0e-5}
  l1: {value: 0.2130, precision: 1.0e-5}
  l2: {value: 0.1888, precision: 1.0e-5}
  l3: {value: 0.1878, precision: 1.0e-5}
  l4: {value: 0.2130, precision: 1.0e-5}
working_mode: elbows-out
dynamics:
  m3:  {value: 0.40,    uncertainty: 0.02}
  zz1: {value: 1.83e-2, uncertainty: 6.97e-4}
  zz2: {value: 1.96e-2, uncertainty: 6.60e-4}
  fs1: {value: 2.94,    uncertainty: 0.10}
  fs2: {value: 2.95,    uncertainty: 0.09}
  fv1: {value: 6.76,    uncertainty: 0.018}
  fv2: {value: 6.75,    uncertainty: 0.17}
control:
  kp: 1150
  kd: 70
  kq: 5
  control_rate: 250
  sensing_rate: 1000
  cond_threshold: 30
  torque_limit: 20
  max_cond_b: 10
  coulomb_smoothing: 0.05
