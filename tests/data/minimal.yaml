# Valid: only the required keys (no precision, no uncertainty, no control section).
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
