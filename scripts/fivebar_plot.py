"""Shared code of the plot scripts (plot-trajectory, plot-workspace, plot-batch).

Headless (Agg), one look for every figure, strict reading of the project's CSV/YAML files:
a missing file or column is a clear error and exit code 2 (README "Plots").
"""
import csv
import os
import shutil
import subprocess
import sys
import tempfile

import numpy as np

try:
    import yaml
except ImportError:  # python3-yaml (scripts/setup.sh)
    yaml = None

SCRIPT_DIR = os.path.dirname(os.path.realpath(__file__))
DPI = 100

# One palette for all figures.
ASPECT_COLOURS = ["#a6cee3", "#fdbf6f", "#b2df8a", "#cab2d6", "#fb9a99", "#ffff99", "#d9d9d9", "#ccebc5"]
LOCUS = "#d62728"        # Type 2 locus (crossable)
LOCUS_BLOCKED = "#7f7f7f"  # Type 2 locus too close to Type 1 to cross
TYPE1 = "black"          # reach boundary
PLANNED = "#1f77b4"
ACTUAL = "#ff7f0e"
REDUCED = "#e0e0e0"      # shading of the reduced-model interval
VERDICT_COLOURS = {"validated": "#2ca02c", "not_validated": "#d62728", "": "#7f7f7f"}


class PlotError(Exception):
    """An input problem: printed as 'tool: error: ...', exit code 2."""


def pyplot():
    """matplotlib.pyplot on the Agg backend, imported only once the inputs have been read (an
    input error then costs no matplotlib start-up)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import matplotlib.ticker  # noqa: F401
    return plt


def style(paper=False):
    """The house look; paper=True is the print look of --paper: every text 8 pt at final size
    (titles, labels, ticks, legends), thinner lines, PDF fonts embedded (TrueType), SVG text as text."""
    plt = pyplot()
    plt.rcParams.update({
        "figure.dpi": DPI, "savefig.dpi": DPI, "font.size": 9, "axes.titlesize": 10,
        "axes.grid": True, "grid.alpha": 0.3, "axes.spines.top": False, "axes.spines.right": False,
        "legend.fontsize": 8, "legend.framealpha": 0.85, "lines.linewidth": 1.4,
    })
    if paper:
        plt.rcParams.update({
            "font.size": 8, "axes.titlesize": 8, "axes.labelsize": 8, "xtick.labelsize": 8,
            "ytick.labelsize": 8, "legend.fontsize": 8, "lines.linewidth": 1.0,
            "axes.linewidth": 0.6, "grid.linewidth": 0.4, "xtick.major.width": 0.6,
            "ytick.major.width": 0.6, "legend.handlelength": 1.8, "legend.borderpad": 0.3,
            "legend.labelspacing": 0.25, "pdf.fonttype": 42, "svg.fonttype": "none",  # SVG text stays editable text
        })
    return plt


def main(tool, body):
    """Runs body(); PlotError and missing files exit 2 with one line on stderr."""
    try:
        body()
    except PlotError as e:
        print(f"{tool}: error: {e}", file=sys.stderr)
        sys.exit(2)
    except OSError as e:
        print(f"{tool}: error: {e.filename or ''}: {e.strerror}", file=sys.stderr)
        sys.exit(2)


FIGURE_EXTENSIONS = (".png", ".svg", ".pdf")


def check_output(path, option="-o"):
    """An output path the figure can be written to: a known extension, an existing directory."""
    ext = os.path.splitext(path)[1].lower()
    if ext not in FIGURE_EXTENSIONS:
        raise PlotError(f"{option}: '{path}': expected a .png, .svg or .pdf file")
    d = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(d):
        raise PlotError(f"{option}: '{path}': directory '{d}' does not exist")
    return ext


def save(fig, path):
    save_all([(fig, path)])


def save_all(figures):
    """Writes [(fig, path), ...]: every figure to a temporary file beside its path, then renames
    them all, so a failed run leaves no figure (and no half of a set of figures)."""
    plt = pyplot()
    umask = os.umask(0)
    os.umask(umask)
    done = []  # (tmp, path)
    try:
        for fig, path in figures:
            ext = check_output(path)
            fd, tmp = tempfile.mkstemp(suffix=ext, dir=os.path.dirname(os.path.abspath(path)))
            os.close(fd)
            done.append((tmp, path))
            fig.savefig(tmp, format=ext[1:])
            os.chmod(tmp, 0o666 & ~umask)  # mkstemp makes it 0600
        for tmp, path in done:
            os.replace(tmp, path)
    finally:
        for tmp, _ in done:
            if os.path.exists(tmp):
                os.remove(tmp)
    for fig in {id(f): f for f, _ in figures}.values():
        plt.close(fig)


# ---------------------------------------------------------------------------------------------
# Files

def read_csv(path, required, what="CSV"):
    """Columns of a CSV with a header line, as lists of strings. Every name in `required` must be
    present; the error names the file, the missing columns and the ones there are."""
    if not os.path.isfile(path):
        raise PlotError(f"{path}: no such {what} file")
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if not rows:
        raise PlotError(f"{path}: empty file (expected a header line)")
    header = [h.strip() for h in rows[0]]
    missing = [c for c in required if c not in header]
    if missing:
        raise PlotError(f"{path}: missing column(s) {', '.join(missing)} "
                        f"(the file has: {', '.join(header)})")
    data = {h: [] for h in header}
    for n, r in enumerate(rows[1:], start=2):
        if not r or all(not x.strip() for x in r):
            continue
        if len(r) != len(header):
            raise PlotError(f"{path}:{n}: {len(r)} fields, the header has {len(header)}")
        for h, x in zip(header, r):
            data[h].append(x.strip())
    return data


def floats(data, col, path):
    """A column as floats; empty fields are NaN; anything else that is not a number is an error."""
    out = np.empty(len(data[col]))
    for i, x in enumerate(data[col]):
        if x == "":
            out[i] = np.nan
            continue
        try:
            out[i] = float(x)
        except ValueError:
            raise PlotError(f"{path}:{i + 2}: column {col}: '{x}' is not a number") from None
    return out


def read_numeric_csv(path, required, what="CSV", min_rows=2):
    """The required columns as float arrays; other columns (an index, text) are not read."""
    data = read_csv(path, required, what)
    out = {c: floats(data, c, path) for c in required}
    n = len(next(iter(out.values()))) if out else 0
    if n < min_rows:
        raise PlotError(f"{path}: {n} data row(s), at least {min_rows} needed")
    return out


def load_yaml(path, what):
    if yaml is None:
        raise PlotError("python3-yaml is not installed (bash scripts/setup.sh installs it)")
    if not os.path.isfile(path):
        raise PlotError(f"{path}: no such {what} file")
    loader = getattr(yaml, "CSafeLoader", yaml.SafeLoader)
    try:
        with open(path) as f:
            doc = yaml.load(f, Loader=loader)
    except yaml.YAMLError as e:
        raise PlotError(f"{path}: not valid YAML: {e}") from None
    if not isinstance(doc, dict):
        raise PlotError(f"{path}: expected a YAML mapping")
    return doc


def need(doc, path, *keys):
    node = doc
    for i, k in enumerate(keys):
        if not isinstance(node, dict) or k not in node:
            raise PlotError(f"{path}: missing key {'.'.join(keys[:i + 1])}")
        node = node[k]
    return node


def robot_mass(robot_file):
    """m3 (kg) of a robot file (dynamics.m3.value)."""
    doc = load_yaml(robot_file, "robot")
    try:
        return float(need(doc, robot_file, "dynamics", "m3", "value"))
    except (TypeError, ValueError):
        raise PlotError(f"{robot_file}: dynamics.m3.value is not a number") from None


def robot_control(robot_file, key):
    """control.<key> of a robot file, or None when the file has no such key (it is optional)."""
    doc = load_yaml(robot_file, "robot")
    v = (doc.get("control") or {}).get(key)
    try:
        return None if v is None else float(v)
    except (TypeError, ValueError):
        raise PlotError(f"{robot_file}: control.{key} is not a number") from None


CURVE_COLUMNS = ["curve", "kind", "closed", "index", "x", "y", "crossable"]


class Workspace:
    """fivebar-plan --workspace output: the YAML numbers and map, the CSV curves."""

    def __init__(self, yaml_path, curves_path=None):
        doc = load_yaml(yaml_path, "workspace")
        if doc.get("format") != "fivebar-workspace":
            raise PlotError(f"{yaml_path}: format is '{doc.get('format')}', expected fivebar-workspace")
        self.path = yaml_path
        self.doc = doc
        g = need(doc, yaml_path, "robot", "geometry")
        self.geometry = {k: float(g[k]) for k in ("a", "l1", "l2", "l3", "l4")}
        self.robot_file = need(doc, yaml_path, "robot", "file")
        self.robot_name = need(doc, yaml_path, "robot", "name")
        self.mode = need(doc, yaml_path, "robot", "working_mode")
        self.aspects = need(doc, yaml_path, "aspects")
        self.crossing = need(doc, yaml_path, "crossing")
        self.largest = need(doc, yaml_path, "largest_aspect")
        self.max_cond_b = float(need(doc, yaml_path, "options", "max_cond_b"))
        m = need(doc, yaml_path, "map")
        self.origin = np.array(m["origin"], dtype=float)
        self.h = float(m["resolution"])
        nx, ny = int(m["nx"]), int(m["ny"])
        rows = m["rows"]
        if len(rows) != ny:
            raise PlotError(f"{yaml_path}: map.rows has {len(rows)} rows, map.ny is {ny}")
        lab = np.empty((ny, nx), dtype=np.int32)
        for j, r in enumerate(rows):
            vals, counts = np.array(r[0::2]), np.array(r[1::2])
            if counts.sum() != nx:
                raise PlotError(f"{yaml_path}: map row {j} covers {counts.sum()} cells, map.nx is {nx}")
            lab[j] = np.repeat(vals, counts)
        self.labels = lab
        self.extent = [self.origin[0], self.origin[0] + nx * self.h, self.origin[1], self.origin[1] + ny * self.h]
        if curves_path is None:
            curves_path = doc.get("curves_file")
            if not curves_path:
                raise PlotError(f"{yaml_path}: no curves_file in it; give the CSV with --curves")
            if not os.path.isabs(curves_path) and not os.path.isfile(curves_path):
                curves_path = os.path.join(os.path.dirname(yaml_path), os.path.basename(curves_path))
        c = read_csv(curves_path, CURVE_COLUMNS, "workspace curves")
        ids = floats(c, "curve", curves_path).astype(int)
        xs, ys = floats(c, "x", curves_path), floats(c, "y", curves_path)
        cross = floats(c, "crossable", curves_path).astype(int)
        closed = floats(c, "closed", curves_path).astype(int)
        self.curves = []  # (kind, closed, xy (n, 2), crossable (n,))
        for cid in np.unique(ids):
            sel = ids == cid
            kind = c["kind"][int(np.argmax(sel))]
            self.curves.append((kind, bool(closed[sel][0]), np.column_stack([xs[sel], ys[sel]]), cross[sel]))

    def draw(self, ax, aspects=True, legend=True, alpha=1.0, view=None, short=False):
        """Aspects filled, Type 1 boundaries and the Type 2 locus (crossable solid, blocked grey).
        With view = (x0, x1, y0, y1) the legend names only what shows inside it (no empty classes);
        short: labels without areas and thresholds (print figures)."""
        import matplotlib.colors

        def seen(xy):
            if view is None:
                return True
            x0, x1, y0, y1 = view
            return bool(np.any((xy[:, 0] >= x0) & (xy[:, 0] <= x1) & (xy[:, 1] >= y0) & (xy[:, 1] <= y1)))

        if aspects:
            rgba = np.zeros(self.labels.shape + (4,))
            for a in self.aspects:
                col = matplotlib.colors.to_rgba(ASPECT_COLOURS[a["id"] % len(ASPECT_COLOURS)], alpha)
                rgba[self.labels == a["id"]] = col
            ax.imshow(rgba, origin="lower", extent=self.extent, interpolation="nearest", zorder=0)
            if legend:
                cells = self.cell_centres()
                shown = [a for a in self.aspects if seen(cells[self.labels.ravel() == a["id"]])]
                for a in shown[:6]:
                    area = "" if short else f": {a['area']:.4f} m²"
                    ax.fill([], [], color=ASPECT_COLOURS[a["id"] % len(ASPECT_COLOURS)],
                            label=f"aspect {a['id']} (assembly {a['assembly']:+d}){area}")
        first = {"type1": True, "type2": True, "blocked": True}
        for kind, closed, xy, cross in self.curves:
            if closed:
                xy = np.vstack([xy, xy[:1]])
                cross = np.append(cross, cross[:1])
            if kind == "type1":
                lbl = "Type 1 boundary" if first["type1"] and legend and seen(xy) else None
                ax.plot(xy[:, 0], xy[:, 1], color=TYPE1, lw=1.2, zorder=3, label=lbl)
                first["type1"] &= lbl is None
                continue
            # Split the curve into runs of equal crossability.
            start = 0
            for i in range(1, len(xy) + 1):
                if i == len(xy) or cross[i] != cross[start]:
                    seg = xy[start:min(i + 1, len(xy))]
                    ok = cross[start] == 1
                    key = "type2" if ok else "blocked"
                    lbl = None
                    if first[key] and legend and seen(seg):
                        lbl = ("Type 2 locus" + ("" if short else " (crossable)") if ok
                               else f"Type 2 locus, cond(B) > {self.max_cond_b:g}" + ("" if short else " (not crossable)"))
                        first[key] = False
                    ax.plot(seg[:, 0], seg[:, 1], color=LOCUS if ok else LOCUS_BLOCKED,
                            lw=1.6 if ok else 1.2, ls="-" if ok else "--", zorder=4, label=lbl)
                    start = i
        g = self.geometry
        ax.plot([-g["a"] / 2, g["a"] / 2], [0, 0], "ks", ms=4, zorder=5)
        ax.set_xlabel("x (m)")
        ax.set_ylabel("y (m)")
        ax.set_aspect("equal")

    def cell_centres(self):
        """(nx·ny, 2) centres of the map cells, in the order of labels.ravel()."""
        ny, nx = self.labels.shape
        xs = self.origin[0] + (np.arange(nx) + 0.5) * self.h
        ys = self.origin[1] + (np.arange(ny) + 0.5) * self.h
        gx, gy = np.meshgrid(xs, ys)
        return np.column_stack([gx.ravel(), gy.ravel()])

    def gain_text(self):
        c = self.crossing
        return (f"crossing gains {c['gain_percent']:+.1f} % over the largest aspect "
                f"({self.largest['area']:.4f} → {c['area']:.4f} m²)")

    def label_point(self, aspect_id):
        """A point well inside an aspect (for its label): the cell nearest the centroid among
        those that survive the most erosions of the aspect's (subsampled) mask."""
        step = max(1, int(round(0.004 / self.h)))
        mask = self.labels[::step, ::step] == aspect_id
        if not mask.any():
            return None
        best = mask
        while mask.any():
            best = mask
            m = mask.copy()
            m[1:, :] &= mask[:-1, :]
            m[:-1, :] &= mask[1:, :]
            m[:, 1:] &= mask[:, :-1]
            m[:, :-1] &= mask[:, 1:]
            mask = m
        jj, ii = np.nonzero(best)
        xs = self.origin[0] + (ii * step + 0.5) * self.h
        ys = self.origin[1] + (jj * step + 0.5) * self.h
        c = next(a["centroid"] for a in self.aspects if a["id"] == aspect_id)
        k = int(np.argmin((xs - c[0]) ** 2 + (ys - c[1]) ** 2))
        return xs[k], ys[k]


def find_fivebar_plan():
    exe = os.environ.get("FIVEBAR_PLAN") or shutil.which("fivebar-plan")
    # Then the build tree beside scripts/, or the installed prefix (share/fivebar-plan/scripts -> bin).
    for cand in (os.path.join(SCRIPT_DIR, "..", "build", "apps", "fivebar-plan"),
                 os.path.join(SCRIPT_DIR, "..", "..", "..", "bin", "fivebar-plan")):
        if not exe and os.path.isfile(cand):
            exe = cand
    if not exe:
        raise PlotError("fivebar-plan not found (set FIVEBAR_PLAN, put it on PATH, or give --workspace WS.yaml)")
    return exe


def compute_workspace(robot=None, mode=None):
    """Runs fivebar-plan --workspace into a temporary directory and loads the result."""
    exe = find_fivebar_plan()
    with tempfile.TemporaryDirectory() as d:
        cmd = [exe, "--workspace", "-q", "-o", os.path.join(d, "ws.yaml"), "--curves", os.path.join(d, "ws.csv")]
        if robot:
            cmd += ["--robot", robot]
        if mode:
            cmd += ["--working-mode", mode]
        r = subprocess.run(cmd, capture_output=True, text=True)
        if r.returncode != 0:
            raise PlotError(f"{' '.join(cmd)} failed (exit {r.returncode}): {r.stderr.strip()}")
        return Workspace(os.path.join(d, "ws.yaml"), os.path.join(d, "ws.csv"))


def workspace_from_args(args):
    if getattr(args, "workspace", None):
        return Workspace(args.workspace, getattr(args, "curves", None))
    return compute_workspace(getattr(args, "robot", None), getattr(args, "working_mode", None))


def shade(ax, t, mask, label=None):
    """Shades the intervals of t where mask holds."""
    mask = np.asarray(mask, dtype=bool)
    if not mask.any():
        return
    edges = np.flatnonzero(np.diff(np.concatenate([[0], mask.astype(int), [0]])))
    for k, (i, j) in enumerate(zip(edges[0::2], edges[1::2])):
        t0 = t[i - 1] if i > 0 else t[i]
        t1 = t[min(j, len(t) - 1)]
        ax.axvspan(0.5 * (t0 + t[i]), 0.5 * (t[j - 1] + t1), color=REDUCED, zorder=0,
                   label=label if k == 0 else None)
