# Valid: a control section giving only some keys; the others keep their defaults.
name: partial control
geometry:
  a:  {value: 0.2822, precision: 0}
  l1: {value: 0.2130}
  l2: {value: 0.1888}
  l3: {value: 0.1878}
  l4: {value: 0.2130}
working_mode: "-+"
dynamics:
  m3:  {value: 0.40, uncertainty: 0.02}
  zz1: {value: 1.83e-2}
  zz2: {value: 1.96e-2}
  fs1: {value: 2.94}
  fs2: {value: 2.95}
  fv1: {value: 6.76}
  fv2: {value: +6.75}
control:
  kp: +900
  control_rate: 500
  sensing_rate: 500   # ratio 1 is an integer multiple too
