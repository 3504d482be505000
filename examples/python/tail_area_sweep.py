"""Design sweep of the horizontal-tail area: the pitch-mode locus of the 8-state model and the
pitch-heave derivative M_w, from Python (issue 23, example 1).

    PYTHONPATH=build/release/python python3 examples/python/tail_area_sweep.py --out /tmp/ht

For each tail area (a fraction of the case's own `horizontal_tail.area_m2`) the case is loaded
from its modified text, trimmed at --speed (wake off) and linearized; the modes are tracked over
the sweep. Writes tail_area_sweep.png (matplotlib, Agg) and tail_area_sweep.csv into --out.
"""

import argparse
import copy
import json
import os
import sys

import numpy as np

import heliwake


def thaw(view):
    """A plain, writable copy of a Case.data view."""
    if hasattr(view, "items"):
        return {k: thaw(v) for k, v in view.items()}
    if isinstance(view, tuple):
        return [thaw(v) for v in view]
    return copy.copy(view)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--case", default=os.path.join(os.path.dirname(__file__), "..", "..",
                                                   "cases", "bo105.json"))
    p.add_argument("--speed", type=float, default=60.0, help="airspeed, kt")
    p.add_argument("--fractions", default="0.5,0.75,1,1.25,1.5",
                   help="tail areas as fractions of the case's")
    p.add_argument("--out", required=True, help="output folder")
    a = p.parse_args(argv)

    base = heliwake.load_case(a.case)
    area0 = base.data["horizontal_tail"]["area_m2"]
    fractions = [float(f) for f in a.fractions.split(",")]
    areas, mw, models = [], [], []
    for f in fractions:
        doc = thaw(base.data)
        doc["horizontal_tail"]["area_m2"] = area0 * f
        case = heliwake.load_case_text(json.dumps(doc), name=f"{base.name}, tail area x{f:g}")
        t = heliwake.trim(case, a.speed)
        if not t.converged:
            print(f"tail area x{f:g}: trim failed ({t.status}): {t.message}", file=sys.stderr)
            continue
        lin = heliwake.linearize(t)
        d = {name: value for name, value, _ in lin.derivatives}
        mw_unit = {name: unit for name, _, unit in lin.derivatives}["M_w"]
        areas.append(area0 * f)
        mw.append(d["M_w"])
        models.append(lin.reduced)
    if not models:
        print("no point trimmed", file=sys.stderr)
        return 1
    tracked = heliwake.modes(models)

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(10, 4.2))
    # The pitch-axis modes: the branches whose label is a longitudinal mode.
    longitudinal = ("phugoid", "short_period", "heave", "pitch")
    branches = {}
    for step, ms in enumerate(tracked):
        for m in ms:
            if any(m["branch_label"].startswith(k) for k in longitudinal) and m["imag"] >= 0:
                branches.setdefault((m["branch"], m["branch_label"]), []).append(
                    (areas[step], m["real"], m["imag"]))
    rows = []
    far = []  # fast real roots (pitch subsidence) left of the window: named in the title
    for (b, label), pts in sorted(branches.items()):
        pts = np.array(pts)
        for area, re, im in pts:
            rows.append(f"{area!r},{label},{re!r},{im!r}")
        if pts[:, 1].min() < -2.0:
            far.append(f"{label} {pts[0, 1]:.3f} to {pts[-1, 1]:.3f} 1/s")
            continue
        ax1.plot(pts[:, 1], pts[:, 2], "o-", label=f"{label} (branch {b})")
        ax1.annotate("small tail", pts[0, 1:], fontsize=7)
    ax1.axvline(0.0, color="k", lw=0.5)
    ax1.set_xlabel("real (1/s)")
    ax1.set_ylabel("imag (rad/s)")
    ax1.set_title(f"{base.name}: pitch-axis modes, {a.speed:g} kt"
                  + ("\n(off the plot: " + "; ".join(far) + ")" if far else ""), fontsize=9)
    ax1.legend(fontsize=7)
    ax2.plot(areas, mw, "s-")
    ax2.set_xlabel("horizontal-tail area (m^2)")
    ax2.set_ylabel(f"M_w ({mw_unit})")
    ax2.set_title("pitch-heave derivative M_w")
    fig.tight_layout()
    os.makedirs(a.out, exist_ok=True)
    png = os.path.join(a.out, "tail_area_sweep.png")
    fig.savefig(png, dpi=80)
    with open(os.path.join(a.out, "tail_area_sweep.csv"), "w") as f:
        f.write("area_m2,mode,real_1_s,imag_rad_s\n" + "\n".join(rows) + "\n")
        f.write("\narea_m2,M_w\n" + "".join(f"{x!r},{y!r}\n" for x, y in zip(areas, mw)))
    print(f"{len(areas)} tail areas; M_w from {mw[0]:.4g} to {mw[-1]:.4g}; written {png}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
