# A smaller, hypothetical five-bar: shows that any five-bar geometry is describable. The numbers
# are made up (plausible for a desktop-size prototype), not identified on real hardware. SI units;
# same frame and conventions as fivebar_ifma.yaml.
name: small five-bar (hypothetical)

# Lengths (m) and their assumed calibration precision.
geometry:
  a:  {value: 0.10, precision: 2.0e-5}
  l1: {value: 0.12, precision: 2.0e-5}
  l2: {value: 0.15, precision: 2.0e-5}
  l3: {value: 0.14, precision: 2.0e-5}
  l4: {value: 0.12, precision: 2.0e-5}

working_mode: elbows-out

# Made-up dynamic model of the same form as eq. 19; "uncertainty" is one standard deviation.
dynamics:
  m3:  {value: 0.15,    uncertainty: 0.01}      # kg, equivalent mass at C
  zz1: {value: 4.5e-3,  uncertainty: 2.0e-4}    # kg·m²
  zz2: {value: 4.7e-3,  uncertainty: 2.0e-4}    # kg·m²
  fs1: {value: 0.80,    uncertainty: 0.04}      # N·m, Coulomb
  fs2: {value: 0.85,    uncertainty: 0.04}      # N·m, Coulomb
  fv1: {value: 1.90,    uncertainty: 0.08}      # N·m·s, viscous
  fv2: {value: 1.85,    uncertainty: 0.08}      # N·m·s, viscous

# Keys left out take the defaults (see model/robot.hpp, ControlParams).
control:
  kp: 1600              # 1/s²
  kd: 80                # 1/s
  control_rate: 500     # Hz
  sensing_rate: 2000    # Hz, 4x oversampling
  torque_limit: 6       # N·m per actuator (assumed)
