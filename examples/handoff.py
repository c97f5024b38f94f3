#!/usr/bin/env python3
"""A 250 Hz controller's view of a trajectory CSV in pandas (README "Hand-off to a controller").

Usage: handoff.py TRAJ.csv [--compare-parsers]

Reads the CSV bit-exactly (float_precision="round_trip"), indexes it by k, runs a 250 Hz loop
taking row k at tick k, and splits the feedforward: tau = (tau - tau_friction) + the controller's
own friction compensation (here the sidecar's fv, fs, coulomb_smoothing at the desired velocity,
which must give tau_friction back). --compare-parsers counts the times pandas' default parser and
round_trip read off k / 250, and the rows floor(t * 250) gets wrong. Exit 0 on success, 1 if a
check fails, 2 on bad usage, 77 without pandas (CTest SKIP_RETURN_CODE).
"""
import math
import os
import sys

try:
    import numpy as np
    import pandas as pd
except ImportError:
    print("SKIPPED: python3-pandas not installed")
    sys.exit(77)

RATE = 250.0  # Hz, the controller's rate


def grid_report(df, label):
    """Times off k / RATE, below it, and rows that floor(t * RATE) gets wrong (a last row at t_f
    off the grid, t_f not a multiple of 1 / RATE, is left out)."""
    k = df.index.to_numpy()
    t = df["t"].to_numpy()
    if t[-1] < k[-1] / RATE - 1e-9:
        k, t = k[:-1], t[:-1]
    exact = k / RATE  # the writer's t = k / rate, the same IEEE division
    off = int(np.count_nonzero(t != exact))
    below = int(np.count_nonzero(t < exact))
    wrong = int(np.count_nonzero(np.floor(t * RATE) != k))
    print(f"{label}: {off} of {len(k)} grid times differ from k/{RATE:g} ({below} below), "
          f"floor(t*{RATE:g}) picks the wrong row for {wrong}")
    return off, wrong


def read_friction(csv_path):
    """fv, fs, coulomb_smoothing from the sidecar NAME.meta.yaml (README "Trajectory metadata")."""
    meta = os.path.splitext(csv_path)[0] + ".meta.yaml"
    if not os.path.isfile(meta):
        return None
    import yaml  # python3-yaml, as the plot scripts
    with open(meta) as f:
        fr = yaml.safe_load(f)["friction"]
    return np.array(fr["fv"], float), np.array(fr["fs"], float), float(fr["coulomb_smoothing"])


def main(argv):
    if len(argv) not in (2, 3) or (len(argv) == 3 and argv[2] != "--compare-parsers"):
        print(__doc__.strip().splitlines()[2], file=sys.stderr)
        return 2
    path = argv[1]
    # 17-digit doubles read bit-exactly: pandas' default parser is faster but not exact.
    df = pd.read_csv(path, float_precision="round_trip").set_index("k")
    n = len(df)
    if not (df.index == np.arange(n)).all():
        print(f"{path}: k is not 0, 1, ..., {n - 1}", file=sys.stderr)
        return 1
    failed = False
    if len(argv) == 3:
        grid_report(pd.read_csv(path).set_index("k"), "default parser")
        off, wrong = grid_report(df, "round_trip    ")
        failed |= off != 0 or wrong != 0

    # Arrays before the loop, as a controller would (no pandas look-ups at 250 Hz).
    q = df[["q1", "q2"]].to_numpy()
    qd = df[["q1d", "q2d"]].to_numpy()
    tau = df[["tau1", "tau2"]].to_numpy()
    tau_friction = df[["tau1_friction", "tau2_friction"]].to_numpy()
    friction = read_friction(path)
    residual = 0.0
    for k in range(n):  # tick k at t = k / RATE: row k, by its index
        q_d, qd_d = q[k], qd[k]
        rigid = tau[k] - tau_friction[k]  # the model's torque without friction (eq. 15-16)
        if friction is None:
            own = tau_friction[k]  # no sidecar: keep the file's friction part
        else:
            fv, fs, eps = friction  # the controller's own compensation, here at the desired velocity
            own = fv * qd_d + fs * np.tanh(qd_d / eps)
        command = rigid + own  # + Kp (q_d - q) + Kd (qd_d - qd) on the measured joints
        residual = max(residual, float(np.abs(command - tau[k]).max()))
    failed |= residual > 1e-9 or not math.isfinite(residual)
    print(f"handoff.py: {n} rows at {RATE:g} Hz, |tau| at the ends {np.abs(tau[[0, -1]]).max():.3g} N·m, "
          f"own friction vs tau_friction {residual:.3g} N·m"
          + ("" if friction is not None else " (no sidecar: the file's own)"))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
