"""A Table-2-style comparison from Python (issue 23, example 3): for every wake configuration at
the given speeds, the 8-state mode that the wake moves most, its eigenvalue with the wake off
and on, and the shift of its real part (the paper's measure (a); the study's stability.csv has
the full Table 2 with the response measure).

    PYTHONPATH=build/release/python python3 examples/python/table2_comparison.py --speeds 40

Modes are matched between wake off and on by heliwake's tracking (modal assurance criterion and
eigenvalue distance). Prints a Markdown table; --out writes table2.csv too.
"""

import argparse
import os
import sys

import heliwake


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--case", default=os.path.join(os.path.dirname(__file__), "..", "..",
                                                   "cases", "bo105.json"))
    p.add_argument("--speeds", default="40", help="comma list, kt")
    p.add_argument("--configs", default="ht,vf,tr,tb,cw,all")
    p.add_argument("--out", help="folder for table2.csv")
    a = p.parse_args(argv)
    case = heliwake.load_case(a.case)
    speeds = [float(s) for s in a.speeds.split(",")]
    rows = []
    for speed in speeds:
        off_trim = heliwake.trim(case, speed)
        if not off_trim.converged:
            print(f"{speed:g} kt, wake off: trim failed", file=sys.stderr)
            continue
        off = heliwake.linearize(off_trim).reduced
        for cfg in a.configs.split(","):
            t = heliwake.trim(case, speed, wake=cfg)
            if not t.converged:
                rows.append((speed, cfg, "trim failed", None, None, None))
                continue
            on = heliwake.linearize(t).reduced
            steps = heliwake.modes([off, on])
            by_branch = {m["branch"]: m for m in steps[1]}
            best = None
            for m in steps[0]:
                n = by_branch.get(m["branch"])
                if n is None or m["imag"] < 0:
                    continue
                d = n["real"] - m["real"]
                if best is None or abs(d) > abs(best[3]):
                    best = (m["branch_label"], m["eigenvalue"], n["eigenvalue"], d)
            rows.append((speed, cfg) + best)
    print("| speed (kt) | wake | mode | wake off | wake on | delta real (1/s) |")
    print("|---:|---|---|---|---|---:|")
    lines = ["speed_kt,config,mode,real_off,imag_off,real_on,imag_on,delta_real_1_s"]
    for speed, cfg, mode, off_l, on_l, d in rows:
        if off_l is None:
            print(f"| {speed:g} | {cfg} | {mode} | | | |")
            continue
        print(f"| {speed:g} | {cfg} | {mode} | {off_l.real:+.4f}{off_l.imag:+.4f}j | "
              f"{on_l.real:+.4f}{on_l.imag:+.4f}j | {d:+.4f} |")
        lines.append(f"{speed!r},{cfg},{mode},{off_l.real!r},{off_l.imag!r},{on_l.real!r},"
                     f"{on_l.imag!r},{d!r}")
    if a.out:
        os.makedirs(a.out, exist_ok=True)
        with open(os.path.join(a.out, "table2.csv"), "w") as f:
            f.write("\n".join(lines) + "\n")
    return 0 if len(lines) > 1 else 1


if __name__ == "__main__":
    sys.exit(main())
