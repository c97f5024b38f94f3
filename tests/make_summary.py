#!/usr/bin/python3
"""Test helper: a batch summary.csv (columns of README "Batch summary") made by running
fivebar-plan on a row of crossings, for testing plot-batch before the batch mode lands.
Peaks come from the planned trajectories. --fake-verdicts marks every planned row alternately
validated / not_validated (SYNTHETIC, only to draw both colours; no simulation is run).
Usage: make_summary.py FIVEBAR_PLAN OUT_DIR [--fake-verdicts]"""
import csv
import os
import subprocess
import sys

COLUMNS = ("id,status,message,start_x,start_y,singular_x,singular_y,end_x,end_y,t_cross,duration,peak_tau1,"
           "peak_tau2,objective,solver_status,verdict,success_rate,file").split(",")


def status_of(err):
    for key, name in (("unreachable", "unreachable"), ("same assembly mode", "same_assembly_mode"),
                      ("from the Type 2 locus", "off_locus")):
        if key in err:
            return name
    return "validation_failed" if "grid" in err else "bad_input"


def main(exe, out, fake):
    os.makedirs(out, exist_ok=True)
    rows = []
    for i in range(12):
        dx = -0.12 + 0.022 * i
        start, sing, end = (dx + 0.05, 0.3), (dx, 0.2), (dx - 0.05, 0.1)
        f = os.path.join(out, f"traj_{i:03d}.csv")
        cmd = [exe, "--start", "%g,%g" % start, "--singular", "%g,%g" % sing, "--snap", "--end", "%g,%g" % end,
               "-o", f]
        r = subprocess.run(cmd, capture_output=True, text=True)
        row = dict.fromkeys(COLUMNS, "")
        row.update(id=i, start_x=start[0], start_y=start[1], end_x=end[0], end_y=end[1], t_cross=0.5, duration=1)
        if r.returncode == 0:
            with open(f) as fh:
                tr = list(csv.DictReader(fh))
            row.update(status="ok", file=os.path.basename(f),
                       peak_tau1=max(abs(float(x["tau1"])) for x in tr),
                       peak_tau2=max(abs(float(x["tau2"])) for x in tr))
            # The snapped singular point is where det A changes sign: take the sample of largest cond(A).
            k = max(range(len(tr)), key=lambda j: float(tr[j]["cond_a"]))
            row.update(singular_x=tr[k]["x"], singular_y=tr[k]["y"])
            if fake:
                row.update(verdict="validated" if i % 2 == 0 else "not_validated",
                           success_rate=1.0 if i % 2 == 0 else 0.25)
        else:
            err = r.stderr.strip().splitlines()[-1] if r.stderr.strip() else ""
            row.update(status=status_of(err), message=err.replace(",", ";"), singular_x=sing[0], singular_y=sing[1])
        rows.append(row)
    with open(os.path.join(out, "summary.csv"), "w", newline="") as fh:
        w = csv.DictWriter(fh, COLUMNS)
        w.writeheader()
        w.writerows(rows)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2], "--fake-verdicts" in sys.argv[3:])
