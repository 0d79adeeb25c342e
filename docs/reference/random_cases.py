"""Paths the optimiser was not tuned on, drawn at random, with their jerk-limited optima by
`jerk_optimum.py` (direct transcription, CasADi + IPOPT), for `planner/tests/pcm_optimal.rs`.

  pip install casadi numpy scipy
  python random_cases.py [N]    (writes random_cases.json beside this script)

Three kinds, two of each, from numpy's generator seeded with 17 (the figures depend on nothing
else): splines through five random points (trajgen's `shape = "waypoints"`: the natural cubic
spline by normalised chord length), helices of random radius, turns, rise and start angle about
+z under per-axis limits, and circles in a random tilted plane under magnitude limits (whose
optimum is that of the same circle in any plane from any start: the reference is solved flat).
Every path lies in the Scorbot's workspace (0.28-0.5 m from its base axis, z 0.2-0.4 m); the
test plans them with joint limits far above what the task limits let the arm reach."""
import json, sys
import numpy as np, casadi as ca
from scipy.interpolate import CubicSpline
from jerk_optimum import solve


def spline_path(points):
    p = np.asarray(points, float)
    chord = np.linalg.norm(np.diff(p, axis=0), axis=1)
    t = np.concatenate([[0.0], np.cumsum(chord)]) / chord.sum()
    cs = CubicSpline(t, p, bc_type="natural")
    c = cs.c  # (4, pieces, 3): P = sum_k c[k] (s - t_i)^(3 - k) on [t_i, t_i+1]

    def path(s):
        out = None
        for i in reversed(range(len(t) - 1)):
            u = s - t[i]
            piece = ca.vertcat(*[sum(c[k, i, d] * u ** (3 - k) for k in range(4)) for d in range(3)])
            out = piece if out is None else ca.if_else(s < t[i + 1], piece, out)
        return out
    return path


def helix_path(centre, radius, turns, rise, start):
    def path(s):
        th = start + 2 * np.pi * turns * s
        return ca.vertcat(centre[0] + radius * ca.cos(th), centre[1] + radius * ca.sin(th), centre[2] + rise * s)
    return path


def circle_path(radius, turns):
    def path(s):
        th = 2 * np.pi * turns * s
        return ca.vertcat(radius * ca.cos(th), radius * ca.sin(th), 0 * s)
    return path


def workspace_point(rng):
    r, phi, z = rng.uniform(0.3, 0.48), rng.uniform(-0.6, 0.6), rng.uniform(0.22, 0.38)
    return [round(r * np.cos(phi), 4), round(r * np.sin(phi), 4), round(z, 4)]


def main():
    N = int(sys.argv[1]) if len(sys.argv) > 1 else 400
    rng = np.random.default_rng(17)
    cases = []
    for i in range(2):
        pts = [workspace_point(rng) for _ in range(5)]
        lim = [round(v, 3) for v in (rng.uniform(0.2, 0.4), rng.uniform(0.8, 2.0), rng.uniform(4.0, 12.0))]
        cases.append({"case": f"spline-{i}", "kind": "spline", "points": pts, "limits": lim, "norm": False,
                      "path": spline_path(pts), "T0": 3.0})
    for i in range(2):
        radius, turns = round(rng.uniform(0.05, 0.12), 4), round(rng.uniform(0.5, 2.0), 3)
        rise, start = round(rng.uniform(-0.1, 0.1), 4), round(rng.uniform(-np.pi, np.pi), 4)
        centre = [round(rng.uniform(0.33, 0.4), 4), round(rng.uniform(-0.1, 0.1), 4), round(rng.uniform(0.22, 0.3), 4)]
        lim = [round(v, 3) for v in (rng.uniform(0.2, 0.4), rng.uniform(0.8, 2.0), rng.uniform(4.0, 12.0))]
        cases.append({"case": f"helix-{i}", "kind": "helix", "centre": centre, "radius": radius, "turns": turns,
                      "rise": rise, "start_angle": start, "limits": lim, "norm": False,
                      "path": helix_path(centre, radius, turns, rise, start), "T0": 4.0})
    for i in range(2):
        radius, turns = round(rng.uniform(0.05, 0.12), 4), round(rng.uniform(0.5, 1.5), 3)
        normal = rng.normal(size=3); normal[2] = abs(normal[2]) + 0.5; normal = normal / np.linalg.norm(normal)
        centre = [round(rng.uniform(0.33, 0.4), 4), round(rng.uniform(-0.1, 0.1), 4), round(rng.uniform(0.25, 0.32), 4)]
        lim = [round(v, 3) for v in (rng.uniform(0.2, 0.4), rng.uniform(0.8, 2.0), rng.uniform(4.0, 12.0))]
        cases.append({"case": f"circle-{i}", "kind": "circle", "centre": centre, "radius": radius, "turns": turns,
                      "normal": [round(v, 4) for v in normal], "limits": lim, "norm": True,
                      "path": circle_path(radius, turns), "T0": 3.0})
    out = []
    for c in cases:
        v, a, j = c["limits"]
        T, status = solve(c.pop("path"), v, a, j, c["norm"], c.pop("T0"), N)
        c.update({"N": N, "duration": T, "status": status})
        print(c["case"], T, status, file=sys.stderr)
        out.append(c)
    # A file of its own: IPOPT prints its banner on stdout.
    with open(__file__.replace("random_cases.py", "random_cases.json"), "w") as f:
        json.dump({"generator": "docs/reference/random_cases.py", "seed": 17, "cases": out}, f, indent=1)
        f.write("\n")


if __name__ == "__main__":
    main()
