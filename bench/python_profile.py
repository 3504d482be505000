"""Profile of a Python loop of trims and linearizations (docs/performance.md, "Python"):
how much of the time is spent outside the C++ core (heliwake._core's functions).

    PYTHONPATH=build/release/python python3 bench/python_profile.py [--count 100]

Runs `count` trims (speeds evenly spaced over 0..140 kt, wake off) each followed by a
linearization and its 8-state modes, under cProfile; the time inside heliwake._core's built-in
functions is the core's, everything else (the argument checks and conversions of
heliwake/__init__.py, the loop, numpy copies) is outside.
"""

import argparse
import cProfile
import os
import pstats
import sys
import time

import heliwake


def loop(case, speeds):
    out = []
    for s in speeds:
        t = heliwake.trim(case, s)
        if t.converged:
            lin = heliwake.linearize(t)
            out.append((lin.reduced.A, heliwake.modes(lin.reduced)))
    return out


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--count", type=int, default=100)
    p.add_argument("--case", default=os.path.join(os.path.dirname(__file__), "..", "cases",
                                                  "bo105.json"))
    a = p.parse_args()
    case = heliwake.load_case(a.case)
    speeds = [140.0 * k / (a.count - 1) for k in range(a.count)]
    prof = cProfile.Profile()
    t0 = time.perf_counter()
    prof.enable()
    out = loop(case, speeds)
    prof.disable()
    wall = time.perf_counter() - t0
    st = pstats.Stats(prof)
    core = 0.0
    total = st.total_tt
    rows = []
    for (filename, _, name), (cc, nc, tt, ct, callers) in st.stats.items():
        if filename == "~" and "heliwake._core" in name:
            core += tt
            rows.append((tt, nc, name))
    print(f"{a.count} trims + linearizations ({len(out)} linearized), wall {wall:.3f} s, "
          f"profiled {total:.3f} s")
    for tt, nc, name in sorted(rows, reverse=True):
        print(f"  {name:<55} {nc:5d} calls {tt:8.3f} s")
    outside = total - core
    print(f"inside the C++ core {core:.3f} s, outside {outside:.3f} s "
          f"= {100.0 * outside / total:.2f} % of the profiled time")
    return 0


if __name__ == "__main__":
    sys.exit(main())
