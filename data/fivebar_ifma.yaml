# IFMA five-bar prototype (Briot et al., "Design of a Controller for Enlarging Parallel Robots
# Workspace through Type 2 Singularity Crossing"). SI units throughout.
# Frame (README "Conventions"): origin midway between the actuated joints A = (-a/2, 0) and
# E = (a/2, 0), x along AE, y up; q1 (at A) and q2 (at E) from +x, counter-clockwise positive.
name: IFMA five-bar

# Table I: lengths and their calibration precision (m).
geometry:
  a:  {value: 0.2822, precision: 1.0e-5}
  l1: {value: 0.2130, precision: 1.0e-5}
  l2: {value: 0.1888, precision: 1.0e-5}
  l3: {value: 0.1878, precision: 1.0e-5}
  l4: {value: 0.2130, precision: 1.0e-5}

# Inverse-kinematics branch: elbows-out ("+-": B left of A->C, D right of E->C), elbows-in ("-+"), "++", "--".
working_mode: elbows-out

# Identified dynamic model, eq. 19 (typos corrected: README "Where the physics and the paper
# disagree"). The paper's "±" is taken as one standard deviation. fv1's ±0.018 is the published
# value; it is probably a typo for ±0.18.
dynamics:
  m3:  {value: 0.40,    uncertainty: 0.02}      # kg, equivalent mass at C
  zz1: {value: 1.83e-2, uncertainty: 6.97e-4}   # kg·m²
  zz2: {value: 1.96e-2, uncertainty: 6.60e-4}   # kg·m²
  fs1: {value: 2.94,    uncertainty: 0.10}      # N·m, Coulomb
  fs2: {value: 2.95,    uncertainty: 0.09}      # N·m, Coulomb
  fv1: {value: 6.76,    uncertainty: 0.018}     # N·m·s, viscous (published ±; probably ±0.18)
  fv2: {value: 6.75,    uncertainty: 0.17}      # N·m·s, viscous

# Friction beyond eq. 19, used only by the simulator's exact friction models (`fivebar-sim
# --plant-friction coulomb|stribeck`, `--plant-profile realistic`). ASSUMED: the paper identifies
# only fs and fv. Breakaway 1.15 x fs, within the 1.1-1.5 of geared drives in Armstrong-Helouvry,
# Dupont and Canudas de Wit, Automatica 30(7), 1994; Stribeck velocity of the order they report
# for such drives (0.01-0.1 rad/s at the joint, taken low).
friction:
  fs_static1: {value: 3.38, uncertainty: 0.15}  # N·m, breakaway torque, joint 1 (ASSUMED)
  fs_static2: {value: 3.39, uncertainty: 0.15}  # N·m, breakaway torque, joint 2 (ASSUMED)
  stribeck_velocity: {value: 0.02, uncertainty: 0.005}  # rad/s (ASSUMED)

control:
  kp: 1150              # 1/s², eq. 18 (the values the paper used; eq. 17 does not give them)
  kd: 70                # 1/s, eq. 18
  control_rate: 250     # Hz, CTC period 4 ms
  sensing_rate: 1000    # Hz, encoders read and differenced at 1 kHz (oversampling)
  cond_threshold: 30    # cond(A) above which the reduced model tau = w_b (eq. 16) is used
  torque_limit: 20      # N·m per actuator. ASSUMED: the paper does not state the motors' limit.
  max_cond_b: 10        # Type 1 clearance: cond(B) = 1/min|sin(proximal, distal)| must stay below
  coulomb_smoothing: 0.05  # rad/s: the model's sign(qd) is tanh(qd / 0.05) (see README, friction)
  # The law's friction term at the measured velocity (the paper's), ki 0 (the paper's PD law).
  # README "Friction and the integration step" measures desired+error and ki 10000, which do
  # better on the realistic plant profile but lose the crossing elsewhere.
  friction_compensation: measured
  ki: 0                 # 1/s^3, integral action off
  integral_limit: 0.01  # rad·s, anti-windup clamp when ki > 0
