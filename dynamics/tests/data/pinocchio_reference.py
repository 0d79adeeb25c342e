#!/usr/bin/env python3
"""Independent reference data for the dynamics: Pinocchio's `rnea` (inverse dynamics) and
`crba` (joint-space mass matrix) on robots/ur5.urdf and dynamics/tests/data/twisted4.urdf,
written to dynamics/tests/data/pinocchio_reference.json.

The Rust test (dynamics/tests/reference.rs) reads the JSON and needs no Python. Regenerate with

    pip install pin numpy
    python3 dynamics/tests/data/pinocchio_reference.py

For each robot the JSON holds the URDF path (relative to the workspace root), the gravity used
(standard gravity, 9.80665 m/s^2 down the root link's z axis, the crate's default; Pinocchio's
own default is 9.81) and 20 samples drawn from a fixed seed: q (rad or m), v = q dot, a = q
double-dot, tau = rnea(q, v, a) and mass_matrix = crba(q) (n rows of n, both triangles).
twisted4.urdf has unaligned joint axes, a prismatic joint, rotated joint origins, inertial
frames with non-zero rpy, full inertia tensors and a massive link behind a fixed joint, so every
term of the frame handling is exercised.
"""

import json
from pathlib import Path

import numpy as np
import pinocchio as pin

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent.parent.parent
ROBOTS = ["robots/ur5.urdf", "dynamics/tests/data/twisted4.urdf"]
GRAVITY = [0.0, 0.0, -9.80665]


def samples(model, rng, count=20):
    out = []
    for _ in range(count):
        q = rng.uniform(-1.5, 1.5, model.nq)
        # prismatic joints: stay near their range
        for j in range(1, model.njoints):
            if model.joints[j].shortname().startswith("JointModelP"):
                q[model.joints[j].idx_q] = rng.uniform(-0.2, 0.2)
        v = rng.uniform(-2.0, 2.0, model.nv)
        a = rng.uniform(-5.0, 5.0, model.nv)
        data = model.createData()
        tau = pin.rnea(model, data, q, v, a)
        m = pin.crba(model, data, q)
        m = np.triu(m) + np.triu(m, 1).T
        out.append(
            {
                "q": q.tolist(),
                "v": v.tolist(),
                "a": a.tolist(),
                "tau": np.asarray(tau).tolist(),
                "mass_matrix": m.tolist(),
            }
        )
    return out


def main():
    rng = np.random.default_rng(20061224)
    robots = []
    for rel in ROBOTS:
        model = pin.buildModelFromUrdf(str(ROOT / rel))
        assert model.nq == model.nv, f"{rel}: only revolute and prismatic joints"
        model.gravity.linear = np.array(GRAVITY)
        robots.append(
            {
                "urdf": rel,
                "pinocchio": pin.__version__,
                "joints": [model.names[j] for j in range(1, model.njoints)],
                "gravity": GRAVITY,
                "samples": samples(model, rng),
            }
        )
    path = HERE / "pinocchio_reference.json"
    path.write_text(json.dumps({"robots": robots}, indent=1) + "\n")
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
