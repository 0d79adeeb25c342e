"""TOPP-RA reference figures for the PCM planner tests (acceleration-limited, jerk unbounded).

What it computes
----------------
The time-optimal, rest-to-rest (path speed 0 at both ends) duration found by TOPP-RA under per-coordinate
velocity and acceleration limits (no jerk limit), for the thesis paths below, on uniform grids of
G in {101, 201, 501, 1001, 2001, 4001} gridpoints (the issue's reference figure is G = 4001):

  helix        (6.1)  P(s) = [0.25 cos 2πs, 0.25 sin 2πs, 0.15 + 0.2085 s]   v = 0.37, a = 0.89 per task axis
  spiral       (6.5)  P(s) = [0.05 s cos 4πs, 0.05 s sin 4πs]                  v = 0.45, a = 2.5  per task axis
  helix-joint         the helix through the closed-form Scorbot IK (elbow up, branch +1, q1 unwrapped)
                                                                               v = 1.0,  a = 2.0  per joint
  line         (6.2)  P(s) = [0.4, 0.3 s - 0.1, 0.2 s + 0.3]                   v = 0.37, a = 0.89 per task axis

Each duration is, exactly as asked,

  ss = np.linspace(0, 1, 4001); P = path sampled at ss (the limited coordinates, shape (4001, dof))
  toppra.algorithm.TOPPRA([JointVelocityConstraint(vlim), JointAccelerationConstraint(alim)],
                          SplineInterpolator(ss, P), gridpoints=np.linspace(0, 1, G),
                          parametrizer="ParametrizeConstAccel").compute_trajectory(0, 0).duration

with vlim = [v] * dof and alim = [a] * dof (toppra makes them symmetric [-v, v]), default
discretisation (Interpolation), default solver wrapper (seidel: the only one available without
qpoases/cvxpy), SplineInterpolator's default bc_type ("not-a-knot" cubic).

The "line-norm" case (limits on the magnitude of velocity and acceleration) cannot be written with
TOPP-RA's joint constraints, so for the line the script also writes the exact closed forms of the 1-D
acceleration-limited rest-to-rest profile (trapezoid, i.e. bang-coast-bang, or triangle, bang-bang):
  "line":      per-axis limits. P_s = (0, 0.3, 0.2) is constant, so ṡ <= min_i v/|P_s,i| = v/0.3 and
               s̈ <= min_i a/|P_s,i| = a/0.3 (binding axis y): a 1-D profile over distance 0.3 with v, a.
  "line-norm": magnitude limits: distance sqrt(0.3² + 0.2²) with v, a on the magnitude.

Diagnostic (key "diagnostic_exact_path"): the same TOPP-RA call but with a path object that evaluates
the analytic P, P_s, P_ss (no spline), to separate the spline's artefacts from the grid's; for
helix-joint the derivatives come from CasADi's symbolic differentiation of the IK (skipped without
casadi). Diagnostic (key "diagnostic_tiny_1e-12"): the stock call with toppra's forward-pass back-off
TINY (1e-8, subtracted from x = ṡ² at every forward step, so its cost grows with G) lowered to 1e-12;
with it the line converges to its closed form, and "richardson_estimate_tiny_1e-12" extrapolates the
curved cases (first order in 1/G) to G -> infinity. The stock figures are those under "cases".

The closed-form Scorbot IK is checked against forward kinematics (standard DH, rows (a, d, alpha,
theta_offset) = (0.05, 0.3585, -π/2, 0), (0.3, -0.037, 0, 0), (0.25, 0, 0, 0)): asserted to 1e-12.

How to run
----------
  pip install toppra numpy scipy           # toppra 0.6.10 installed from a binary wheel (cp311)
  python toppra_reference.py               # writes toppra.json next to this file
  python toppra_reference.py --time        # timing only: prints and writes toppra_timing.json next to it

Versions used for the committed JSON: Python 3.11.7, toppra 0.6.10, numpy 2.4.6, scipy 1.17.1
(the JSON records the versions actually used).

Timing mode: wall time (time.perf_counter) of TOPPRA(...) construction + compute_trajectory(0, 0)
on the helix; the SplineInterpolator and the two constraint objects are built once outside the timed
region (their own construction time is recorded separately). Median and min over repetitions after
5 warm-ups, in ms; the load average (os.getloadavg()) is recorded before and after.
"""
import json
import os
import platform
import sys
import time
from importlib.metadata import version

import numpy as np
import toppra
import toppra.algorithm
import toppra.constraint
from toppra.interpolator import AbstractGeometricPath, SplineInterpolator

HERE = os.path.dirname(os.path.abspath(__file__))
GRIDS = [101, 201, 501, 1001, 2001, 4001]
SPLINE_SAMPLES = 4001
TWO_PI = 2 * np.pi


# ---------------------------------------------------------------- paths: value, first, second derivative
def helix(s):
    c, n = np.cos(TWO_PI * s), np.sin(TWO_PI * s)
    p = np.stack([0.25 * c, 0.25 * n, 0.15 + 0.2085 * s], axis=-1)
    ps = np.stack([-0.25 * TWO_PI * n, 0.25 * TWO_PI * c, 0.2085 + 0 * s], axis=-1)
    pss = np.stack([-0.25 * TWO_PI ** 2 * c, -0.25 * TWO_PI ** 2 * n, 0 * s], axis=-1)
    return p, ps, pss


def spiral(s):
    w = 4 * np.pi
    c, n = np.cos(w * s), np.sin(w * s)
    p = np.stack([0.05 * s * c, 0.05 * s * n], axis=-1)
    ps = np.stack([0.05 * (c - w * s * n), 0.05 * (n + w * s * c)], axis=-1)
    pss = np.stack([0.05 * (-2 * w * n - w ** 2 * s * c), 0.05 * (2 * w * c - w ** 2 * s * n)], axis=-1)
    return p, ps, pss


def line(s):
    s = np.asarray(s, dtype=float)
    p = np.stack([0.4 + 0 * s, 0.3 * s - 0.1, 0.2 * s + 0.3], axis=-1)
    ps = np.stack([0 * s, 0.3 + 0 * s, 0.2 + 0 * s], axis=-1)
    return p, ps, 0 * ps


# ---------------------------------------------------------------- Scorbot kinematics
def scorbot_ik(p, branch=+1):  # thesis Table 6.3, standard DH
    a1, d1, a2, d2, a3 = 0.05, 0.3585, 0.3, -0.037, 0.25
    r = np.sqrt(p[0]**2 + p[1]**2 - d2**2)
    q1 = np.arctan2(p[1], p[0]) - np.arctan2(d2, r)
    u, w = r - a1, d1 - p[2]
    q3 = branch * np.arccos((u**2 + w**2 - a2**2 - a3**2) / (2*a2*a3))
    q2 = np.arctan2(w, u) - np.arctan2(a3*np.sin(q3), a2 + a3*np.cos(q3))
    return q1, q2, q3


DH = [(0.05, 0.3585, -np.pi / 2, 0.0), (0.3, -0.037, 0.0, 0.0), (0.25, 0.0, 0.0, 0.0)]


def scorbot_fk(q):
    """Standard DH: A_i = Rz(theta_i) Tz(d_i) Tx(a_i) Rx(alpha_i); returns the origin of frame 3."""
    T = np.eye(4)
    for (a, d, alpha, off), qi in zip(DH, q):
        th = qi + off
        ct, st, ca, sa = np.cos(th), np.sin(th), np.cos(alpha), np.sin(alpha)
        T = T @ np.array([[ct, -st * ca, st * sa, a * ct],
                          [st, ct * ca, -ct * sa, a * st],
                          [0.0, sa, ca, d],
                          [0.0, 0.0, 0.0, 1.0]])
    return T[:3, 3]


def check_ik():
    worst = 0.0
    for s in np.linspace(0, 1, 17):
        p = helix(s)[0]
        err = np.max(np.abs(scorbot_fk(scorbot_ik(p)) - p))
        worst = max(worst, err)
        assert err < 1e-12, (s, err)
    return worst


def helix_joint_exact():
    """Analytic q, q_s, q_ss of the helix through the IK, by CasADi's symbolic differentiation (optional:
    used only for the diagnostic; returns None if casadi is not installed)."""
    try:
        import casadi as ca
    except ImportError:
        return None
    s = ca.SX.sym("s")
    p = ca.vertcat(0.25 * ca.cos(TWO_PI * s), 0.25 * ca.sin(TWO_PI * s), 0.15 + 0.2085 * s)
    q = ca.vertcat(*scorbot_ik_sym(p, ca))
    qs = ca.jacobian(q, s)
    qss = ca.jacobian(qs, s)
    fn = ca.Function("q", [s], [q, qs, qss])

    def f(ss):
        ss = np.atleast_1d(np.asarray(ss, dtype=float))
        vals = [np.array(fn.map(ss.size)(ss.reshape(1, -1))[k]).T for k in range(3)]
        vals[0][:, 0] = np.unwrap(vals[0][:, 0])  # the value is not used by these constraints
        return vals
    return f


def scorbot_ik_sym(p, ca, branch=+1):  # the same IK in CasADi symbols (for the diagnostic)
    a1, d1, a2, d2, a3 = 0.05, 0.3585, 0.3, -0.037, 0.25
    r = ca.sqrt(p[0]**2 + p[1]**2 - d2**2)
    q1 = ca.atan2(p[1], p[0]) - ca.atan2(d2, r)
    u, w = r - a1, d1 - p[2]
    q3 = branch * ca.acos((u**2 + w**2 - a2**2 - a3**2) / (2*a2*a3))
    q2 = ca.atan2(w, u) - ca.atan2(a3*ca.sin(q3), a2 + a3*ca.cos(q3))
    return q1, q2, q3


def helix_joint_samples(ss):
    p = helix(ss)[0]
    q1, q2, q3 = scorbot_ik(p.T)
    return np.stack([np.unwrap(q1), q2, q3], axis=-1)


# ---------------------------------------------------------------- cases
CASES = {  # name: (samples(ss) -> (n, dof), analytic path or None, v, a, coordinates)
    "helix": (lambda ss: helix(ss)[0], helix, 0.37, 0.89, "task"),
    "spiral": (lambda ss: spiral(ss)[0], spiral, 0.45, 2.5, "task"),
    "helix-joint": (helix_joint_samples, "casadi", 1.0, 2.0, "joint"),
    "line": (lambda ss: line(ss)[0], line, 0.37, 0.89, "task"),
}


class ExactPath(AbstractGeometricPath):
    """Analytic path for the diagnostic (same interface as SplineInterpolator)."""

    def __init__(self, f, dof):
        self.f, self._dof = f, dof

    def __call__(self, s, order=0):
        s_arr = np.asarray(s, dtype=float)
        out = self.f(s_arr)[order]
        return out

    @property
    def dof(self):
        return self._dof

    @property
    def path_interval(self):
        return np.array([0.0, 1.0])


def constraints(v, a, dof):
    return [toppra.constraint.JointVelocityConstraint([v] * dof),
            toppra.constraint.JointAccelerationConstraint([a] * dof)]


def with_tiny(value, fn):
    """Run fn with toppra's forward-pass back-off constant TINY (1e-8: x_{i+1} -= TINY at every step,
    reachability_algorithm.py) set to value; restores it afterwards."""
    import toppra.algorithm.reachabilitybased.reachability_algorithm as ra
    old = ra.TINY
    ra.TINY = value
    try:
        return fn()
    finally:
        ra.TINY = old


def toppra_duration(cons, path, G):
    algo = toppra.algorithm.TOPPRA(cons, path, gridpoints=np.linspace(0, 1, G),
                                   parametrizer="ParametrizeConstAccel")
    traj = algo.compute_trajectory(0, 0)
    assert traj is not None, "TOPP-RA failed"
    return float(traj.duration)


def rest_to_rest(D, v, a):
    """Exact 1-D acceleration-limited rest-to-rest time over distance D."""
    if D >= v * v / a:  # reaches v: bang-coast-bang
        return D / v + v / a, "bang-coast-bang"
    return 2.0 * np.sqrt(D / a), "bang-bang"


def versions():
    return {"toppra_version": version("toppra"), "python": platform.python_version(),
            "numpy": np.__version__, "scipy": version("scipy")}


def reference():
    ik_err = check_ik()
    ss = np.linspace(0, 1, SPLINE_SAMPLES)
    out = dict(versions())
    out.update({
        "spline_samples": SPLINE_SAMPLES,
        "call": "toppra.algorithm.TOPPRA([JointVelocityConstraint([v]*dof), JointAccelerationConstraint([a]*dof)], "
                "SplineInterpolator(np.linspace(0, 1, 4001), P), gridpoints=np.linspace(0, 1, G), "
                "parametrizer='ParametrizeConstAccel').compute_trajectory(0, 0).duration",
        "solver_wrapper": "seidel (default)", "discretization": "Interpolation (default)",
        "spline_bc_type": "not-a-knot (default)",
        "ik_fk_max_error": ik_err,
        "cases": {}, "diagnostic_exact_path": {}, "diagnostic_tiny_1e-12": {},
        "richardson_estimate_tiny_1e-12": {},
        "richardson_note": "2*T(4001) - T(2001) of diagnostic_tiny_1e-12: first-order extrapolation to G -> inf "
                           "(the curved cases converge at first order in 1/G)",
    })
    for name, (samples, exact, v, a, coords) in CASES.items():
        P = samples(ss)
        dof = P.shape[1]
        path = SplineInterpolator(ss, P)
        cons = constraints(v, a, dof)
        durs = {str(G): toppra_duration(cons, path, G) for G in GRIDS}
        out["cases"][name] = {"velocity": v, "acceleration": a, "coordinates": coords, "dof": dof,
                              "durations": durs}
        if exact == "casadi":
            exact = helix_joint_exact()
            if exact is not None:  # the analytic path's derivatives match the spline's
                assert np.allclose(exact(ss[1:-1:97])[1], path(ss[1:-1:97], 1), atol=1e-6)
        if exact is not None:
            ep = ExactPath(exact, dof)
            out["diagnostic_exact_path"][name] = {str(G): toppra_duration(cons, ep, G) for G in GRIDS}
        tiny = with_tiny(1e-12, lambda: {str(G): toppra_duration(cons, path, G) for G in GRIDS})
        out["diagnostic_tiny_1e-12"][name] = tiny
        out["richardson_estimate_tiny_1e-12"][name] = 2 * tiny["4001"] - tiny["2001"]
        print(name, durs, file=sys.stderr)
    v, a = 0.37, 0.89
    t_axis, k_axis = rest_to_rest(0.3, v, a)
    t_norm, k_norm = rest_to_rest(float(np.hypot(0.3, 0.2)), v, a)
    out["closed_form"] = {"line": t_axis, "line-norm": t_norm}
    out["closed_form_notes"] = {
        "line": f"per-axis, binding axis y: D = 0.3, v = 0.37, a = 0.89, {k_axis}: T = D/v + v/a",
        "line-norm": f"magnitude: D = sqrt(0.3^2 + 0.2^2), v = 0.37, a = 0.89, {k_norm}: T = D/v + v/a",
    }
    out["helix-joint_notes"] = "q = scorbot_ik(helix(ss)) with branch +1, np.unwrap on q1; FK(IK) asserted to 1e-12"
    with open(os.path.join(HERE, "toppra.json"), "w") as f:
        json.dump(out, f, indent=1)
        f.write("\n")
    print(json.dumps(out, indent=1))


def timing():
    ss = np.linspace(0, 1, SPLINE_SAMPLES)
    P = helix(ss)[0]
    t0 = time.perf_counter(); path = SplineInterpolator(ss, P); t_spline = time.perf_counter() - t0
    t0 = time.perf_counter(); cons = constraints(0.37, 0.89, 3); t_cons = time.perf_counter() - t0
    load_before = os.getloadavg()
    reps = {101: 50, 501: 50, 1001: 50, 2001: 50, 4001: 50}
    res = {}
    for G in [501, 101, 1001, 2001, 4001]:
        grid = np.linspace(0, 1, G)
        def run():
            algo = toppra.algorithm.TOPPRA(cons, path, gridpoints=grid, parametrizer="ParametrizeConstAccel")
            return algo.compute_trajectory(0, 0)
        for _ in range(5):
            run()
        ts = []
        for _ in range(reps[G]):
            t0 = time.perf_counter(); traj = run(); ts.append(time.perf_counter() - t0)
        ts = np.array(ts) * 1e3
        res[str(G)] = {"median_ms": float(np.median(ts)), "min_ms": float(ts.min()), "reps": reps[G],
                       "warmups": 5, "duration_s": float(traj.duration)}
        print(f"G={G}: median {np.median(ts):.3f} ms, min {ts.min():.3f} ms over {reps[G]}", file=sys.stderr)
    out = dict(versions())
    out.update({
        "case": "helix", "spline_samples": SPLINE_SAMPLES,
        "timed": "toppra.algorithm.TOPPRA(cons, path, gridpoints=np.linspace(0,1,G) [built outside], "
                 "parametrizer='ParametrizeConstAccel') construction + compute_trajectory(0, 0)",
        "not_timed": "SplineInterpolator(ss, P) and the two constraint objects (built once; times below)",
        "spline_construction_ms": t_spline * 1e3, "constraint_construction_ms": t_cons * 1e3,
        "clock": "time.perf_counter", "cpus": os.cpu_count(),
        "loadavg_before": list(load_before), "loadavg_after": list(os.getloadavg()),
        "machine": platform.processor() or platform.machine(),
        "gridpoints": res,
    })
    with open(os.path.join(HERE, "toppra_timing.json"), "w") as f:
        json.dump(out, f, indent=1)
        f.write("\n")
    print(json.dumps(out, indent=1))


if __name__ == "__main__":
    if "--time" in sys.argv[1:]:
        timing()
    else:
        reference()
