#!/usr/bin/python3
"""Test helper: a SYNTHETIC simulator log (columns of /tmp/helpers/contracts.md, README "Simulator
log") made from a planner trajectory CSV, for testing the plot scripts before fivebar-sim exists.
Not physics: the "plant" is the plan plus a small made-up lag. Usage: make_sim_log.py TRAJ.csv LOG.csv"""
import csv
import sys

import numpy as np

COLUMNS = ("t,x_des,y_des,x,y,q1_des,q2_des,q1,q2,e_q1,e_q2,e_cart,tau1_cmd,tau2_cmd,tau1,tau2,"
           "cond_a,model,assembly,assembly_des").split(",")


def main(src, dst):
    with open(src) as f:
        rows = list(csv.DictReader(f))
    tr = {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}
    tf = tr["t"][-1]
    t = np.arange(0.0, tf + 0.5 + 1e-9, 1e-3)  # 1 kHz, plus a 0.5 s hold
    tt = np.minimum(t, tf)
    col = {k: np.interp(tt, tr["t"], tr[k]) for k in tr}
    lag = 2e-3 * np.sin(np.pi * np.minimum(t / tf, 1.0)) ** 2  # rad, made up
    det_sign = np.where(tt < tr["t"][np.argmax(tr["cond_a"])], 1, -1)
    out = {
        "t": t, "x_des": col["x"], "y_des": col["y"], "x": col["x"] + 1e-4 * lag, "y": col["y"] - 1e-4 * lag,
        "q1_des": col["q1"], "q2_des": col["q2"], "q1": col["q1"] - lag, "q2": col["q2"] + lag,
        "e_q1": lag, "e_q2": -lag, "e_cart": np.hypot(1e-4 * lag, 1e-4 * lag),
        "tau1_cmd": col["tau1"] + 30 * lag, "tau2_cmd": col["tau2"] - 30 * lag,
        "cond_a": col["cond_a"], "model": np.where(col["cond_a"] > 30, 2, 1),
        "assembly": det_sign, "assembly_des": det_sign,
    }
    out["tau1"] = np.clip(out["tau1_cmd"], -20, 20)
    out["tau2"] = np.clip(out["tau2_cmd"], -20, 20)
    with open(dst, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(COLUMNS)
        for i in range(len(t)):
            w.writerow([repr(float(out[c][i])) if c not in ("model", "assembly", "assembly_des") else int(out[c][i])
                        for c in COLUMNS])


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
