"""The 8-state and 18-state models into python-control (damp, bode, forced_response), against
heliwake's own modes, frequency response and doublet (issue 23, example 2).

    PYTHONPATH=build/release/python python3 examples/python/control_interop.py --speed 40

python-control is not a Debian 12 package: where it is missing (`import control` fails) the same
three checks run against scipy (scipy.linalg.eigvals, scipy.signal.freqresp, scipy.signal.lsim,
Debian's python3-scipy) and the script says so. Exit 1 if a check fails.
"""

import argparse
import os
import sys

import numpy as np

import heliwake


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--case", default=os.path.join(os.path.dirname(__file__), "..", "..",
                                                   "cases", "bo105.json"))
    p.add_argument("--speed", type=float, default=40.0, help="airspeed, kt")
    a = p.parse_args(argv)

    case = heliwake.load_case(a.case)
    t = heliwake.trim(case, a.speed)
    if not t.converged:
        print(f"trim failed ({t.status}): {t.message}", file=sys.stderr)
        return 1
    lin = heliwake.linearize(t)
    reduced, full = lin.reduced, lin.full
    own = heliwake.modes(reduced)
    own_poles = np.sort_complex(np.array([m["eigenvalue"] for m in own]))
    omega = np.logspace(-1, 1, 25)
    own_fr = heliwake.frequency_response(full, omega)
    dbl = heliwake.doublet(lin, input="lon", duration_s=6.0, dt_s=0.02, nonlinear=False)

    try:
        import control
    except ImportError:
        control = None
    failures = 0
    if control is not None:
        backend = f"python-control {control.__version__}"
        sys8 = reduced.to_control()
        sys18 = full.to_control()
        wn, zeta, poles = control.damp(sys8, doprint=False)
        poles = np.sort_complex(np.asarray(poles))
        mag, phase, w = control.bode(sys18, omega, plot=False)
        fr = np.asarray(mag) * np.exp(1j * np.asarray(phase))  # (outputs, inputs, omega)
        fr = np.moveaxis(fr, -1, 0)
        u = np.zeros((len(full.inputs), len(dbl["t"])))
        k = list(full.inputs).index("theta1s")
        u[k] = [np.radians(1.0) * (1 if 1 <= s < 2 else -1 if 2 <= s < 3 else 0)
                for s in np.round(dbl["t"], 9)]
        resp = control.forced_response(sys18, dbl["t"], u)
        y = np.asarray(resp.outputs)
    else:
        import scipy.linalg
        import scipy.signal
        backend = f"scipy {__import__('scipy').__version__} (python-control not found)"
        poles = np.sort_complex(scipy.linalg.eigvals(reduced.A))
        ss = scipy.signal.StateSpace(full.A, full.B, full.C, full.D)
        fr = np.empty((len(omega), len(full.outputs), len(full.inputs)), dtype=complex)
        for j in range(len(full.inputs)):
            sj = scipy.signal.StateSpace(full.A, full.B[:, [j]], full.C, full.D[:, [j]])
            _, h = scipy.signal.freqresp(sj, omega)
            fr[:, :, j] = np.atleast_2d(h).T if h.ndim == 1 else h.T
        k = list(full.inputs).index("theta1s")
        t_s = dbl["t"]
        u = np.zeros((len(t_s), len(full.inputs)))
        u[:, k] = [np.radians(1.0) * (1 if 1 <= s < 2 else -1 if 2 <= s < 3 else 0)
                   for s in np.round(t_s, 9)]
        _, y, _ = scipy.signal.lsim(ss, u, t_s, interp=False)
        y = y.T
        del ss
    # 1. Poles (8-state model).
    err_poles = np.max(np.abs(poles - own_poles) / np.maximum(1.0, np.abs(own_poles)))
    # 2. Frequency response of the 18-state model (all channels).
    err_fr = np.max(np.abs(fr - own_fr) / np.maximum(1e-12, np.abs(own_fr).max()))
    # 3. Linear doublet response (18 states, exact ZOH), the 8 outputs heliwake records.
    idx = [list(full.outputs).index(n) for n in dbl["outputs"]]
    ref = dbl["linear"]
    err_t = np.max(np.abs(y[idx].T - ref)) / max(1e-12, np.abs(ref).max())
    print(f"{case.name} at {a.speed:g} kt, checked with {backend}")
    print("  8-state modes (heliwake):")
    for m in own:
        if m["imag"] >= 0:
            print(f"    {m['label']:<18} {m['real']:+.4f} {m['imag']:+.4f}j  "
                  f"wn {m['wn_rad_s']:.4f} rad/s  zeta {m['damping']:+.4f}")
    # Tolerances: eigenvalues of the same matrix by another LAPACK path (balanced vs not):
    # 1e-8 relative; frequency response: a dense solve against a state-space evaluation, 1e-8
    # of the largest gain; time response: exact ZOH both, by expm, 1e-7 of the peak.
    for name, err, tol in (("poles", err_poles, 1e-8), ("frequency response", err_fr, 1e-8),
                           ("doublet response", err_t, 1e-7)):
        ok = err <= tol
        failures += not ok
        print(f"  {name:<20} max relative difference {err:.2e} (tolerance {tol:g}) "
              f"{'ok' if ok else 'FAILED'}")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
