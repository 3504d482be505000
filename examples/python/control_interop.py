"""The 8-state and 18-state models into python-control (damp, bode, forced_response), against
heliwake's own modes, frequency response and linear chirp response (issue 23, example 2).

    PYTHONPATH=build/release/python python3 examples/python/control_interop.py --speed 40

python-control is not a Debian 12 package: where it is missing (`import control` fails) the same
three checks run against scipy (scipy.linalg.eigvals, scipy.linalg.solve of (jwI - A),
scipy.signal.lsim; Debian's python3-scipy) and the script says so. Exit 1 if a check fails.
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
    # A longitudinal-cyclic frequency sweep (chirp) on the 18-state model; heliwake integrates it
    # with an exact first-order hold, as python-control's forced_response and scipy's lsim do.
    sweep = heliwake.chirp(lin, input="lon", amplitude_deg=0.5, omega_start_rad_s=1.0,
                           omega_end_rad_s=8.0, sweep_s=30.0, dt_s=0.02, nonlinear=False)
    t_s = sweep["t"]
    k = list(full.inputs).index("theta1s")
    u = np.zeros((len(full.inputs), len(t_s)))
    u[k] = sweep["input"]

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
        # bode on one channel (q / theta1s), the whole matrix through frequency_response.
        q = list(full.outputs).index("q")
        mag, phase, _ = control.bode(sys18[q, k], omega, plot=False)
        bode_q = np.asarray(mag).ravel() * np.exp(1j * np.asarray(phase).ravel())
        fr = np.moveaxis(np.asarray(control.frequency_response(sys18, omega).fresp), -1, 0)
        err_bode = np.max(np.abs(bode_q - own_fr[:, q, k]) / np.abs(own_fr[:, q, k]).max())
        if err_bode > 1e-8:
            print(f"  bode q/theta1s differs by {err_bode:.2e} FAILED")
            failures += 1
        y = np.asarray(control.forced_response(sys18, t_s, u).outputs)
    else:
        import scipy.linalg
        import scipy.signal
        backend = f"scipy {__import__('scipy').__version__} (python-control not found)"
        poles = np.sort_complex(scipy.linalg.eigvals(reduced.A))
        ss = scipy.signal.StateSpace(full.A, full.B, full.C, full.D)
        # H(jw) = C (jwI - A)^-1 B + D by LAPACK's general solve (scipy.signal.freqresp goes
        # through a transfer function, ill-conditioned for 18 states).
        n = full.A.shape[0]
        fr = np.array([full.C @ scipy.linalg.solve(1j * w * np.eye(n) - full.A, full.B) + full.D
                       for w in omega])
        _, y, _ = scipy.signal.lsim(ss, u.T, t_s, interp=True)
        y = y.T
    # 1. Poles (8-state model).
    err_poles = np.max(np.abs(poles - own_poles) / np.maximum(1.0, np.abs(own_poles)))
    # 2. Frequency response of the 18-state model (all channels).
    err_fr = np.max(np.abs(fr - own_fr) / np.maximum(1e-12, np.abs(own_fr).max()))
    # 3. Linear chirp response (18 states, exact first-order hold), every state of the model.
    cols = [list(sweep["states"]).index(n) for n in full.outputs]
    ref = sweep["linear"][:, cols]
    err_t = np.max(np.abs(y.T - ref)) / max(1e-12, np.abs(ref).max())
    print(f"{case.name} at {a.speed:g} kt, checked with {backend}")
    print("  8-state modes (heliwake):")
    for m in own:
        if m["imag"] >= 0:
            print(f"    {m['label']:<18} {m['real']:+.4f} {m['imag']:+.4f}j  "
                  f"wn {m['wn_rad_s']:.4f} rad/s  zeta {m['damping']:+.4f}")
    # Tolerances: eigenvalues of the same matrix by another LAPACK path (balanced vs not):
    # 1e-8 relative; frequency response: a dense solve against a state-space evaluation, 1e-8
    # of the largest gain; time response: exact first-order hold both (matrix exponentials
    # computed differently), 1e-7 of the peak.
    for name, err, tol in (("poles", err_poles, 1e-8), ("frequency response", err_fr, 1e-8),
                           ("chirp response", err_t, 1e-7)):
        ok = err <= tol
        failures += not ok
        print(f"  {name:<20} max relative difference {err:.2e} (tolerance {tol:g}) "
              f"{'ok' if ok else 'FAILED'}")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
