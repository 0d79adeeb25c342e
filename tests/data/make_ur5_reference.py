#!/usr/bin/env python3
"""Independent reference data for the UR5: forward kinematics and geometric Jacobian of
robots/ur5.urdf computed by Pinocchio, written to tests/data/ur5_pinocchio.json.

The project's Rust tests read the JSON; they do not need Python. Regenerate with

    pip install pin numpy
    python3 tests/data/make_ur5_reference.py

Each entry of the JSON list holds, for one joint configuration q (6 joint angles, rad):
  position           tool0 origin in the base (world) frame, m
  rotation           tool0 rotation matrix in the base frame, as 3 rows
  rpy                pinocchio.rpy.matrixToRpy(rotation): roll, pitch, yaw with
                     rotation = Rz(yaw) Ry(pitch) Rx(roll) (thesis App. D, URDF convention)
  geometric_jacobian 6 rows x 6 columns: rows 0-2 linear velocity of the tool0 origin, rows 3-5
                     angular velocity, both in base-frame axes (Pinocchio LOCAL_WORLD_ALIGNED)

As a cross-check the script also evaluates the UR5 standard DH table (the numbers of
robots/ur5.toml) with a plain numpy product, and its DH geometric Jacobian, and asserts that
Pinocchio agrees with both to 1e-12.
"""

import json
import math
from pathlib import Path

import numpy as np
import pinocchio as pin

HERE = Path(__file__).resolve().parent
URDF = HERE.parent.parent / "robots" / "ur5.urdf"
OUT = HERE / "ur5_pinocchio.json"
TOL = 1e-12

# UR5 standard DH (Universal Robots' published table; the same numbers as robots/ur5.toml).
HALF_PI = math.pi / 2
DH_A = [0.0, -0.425, -0.39225, 0.0, 0.0, 0.0]
DH_D = [0.089159, 0.0, 0.0, 0.10915, 0.09465, 0.0823]
DH_ALPHA = [HALF_PI, 0.0, 0.0, HALF_PI, -HALF_PI, 0.0]


def configurations():
    """20 fixed configurations: zeros, hand-picked ones, then default_rng(2006) in [-pi, pi]."""
    pi = math.pi
    hand = [
        [0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        [0.0, -pi / 2, 0.0, -pi / 2, 0.0, 0.0],  # the usual UR "home": arm up
        [pi / 2, -pi / 4, pi / 3, -pi / 6, pi / 5, -pi / 7],
        [0.1, 0.2, 0.3, 0.4, 0.5, 0.6],
        [-1.0, -1.0, -1.0, -1.0, -1.0, -1.0],
        [0.3, -1.2, 1.8, -2.1, -pi / 2, 2.5],
        [pi, -pi, pi, -pi, pi, -pi],
    ]
    rng = np.random.default_rng(2006)
    rand = rng.uniform(-pi, pi, size=(20 - len(hand), 6))
    return [list(map(float, q)) for q in hand] + [list(map(float, q)) for q in rand]


def dh_link(a, d, alpha, theta):
    ct, st = math.cos(theta), math.sin(theta)
    ca, sa = math.cos(alpha), math.sin(alpha)
    return np.array([
        [ct, -st * ca, st * sa, a * ct],
        [st, ct * ca, -ct * sa, a * st],
        [0.0, sa, ca, d],
        [0.0, 0.0, 0.0, 1.0],
    ])


def dh_fk_and_jacobian(q):
    """Tool pose and geometric Jacobian (base frame) from the DH table, numpy only."""
    t = np.eye(4)
    origins, axes = [], []
    for i in range(6):
        origins.append(t[:3, 3].copy())
        axes.append(t[:3, 2].copy())
        t = t @ dh_link(DH_A[i], DH_D[i], DH_ALPHA[i], q[i])
    p = t[:3, 3]
    jac = np.zeros((6, 6))
    for i in range(6):
        jac[:3, i] = np.cross(axes[i], p - origins[i])
        jac[3:, i] = axes[i]
    return t, jac


def main():
    model = pin.buildModelFromUrdf(str(URDF))
    data = model.createData()
    assert model.nq == 6 and model.nv == 6, (model.nq, model.nv)
    names = [model.names[i] for i in range(1, model.njoints)]
    assert names == ["shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint",
                     "wrist_1_joint", "wrist_2_joint", "wrist_3_joint"], names
    tool = model.getFrameId("tool0")

    entries = []
    max_fk = max_jac = max_rpy = 0.0
    for q in configurations():
        qv = np.array(q)
        pin.forwardKinematics(model, data, qv)
        pin.updateFramePlacements(model, data)
        pose = data.oMf[tool]
        jac = pin.computeFrameJacobian(model, data, qv, tool, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)
        rot = np.array(pose.rotation)
        pos = np.array(pose.translation)
        rpy = pin.rpy.matrixToRpy(rot)

        t_dh, jac_dh = dh_fk_and_jacobian(q)
        max_fk = max(max_fk, np.abs(t_dh[:3, :3] - rot).max(), np.abs(t_dh[:3, 3] - pos).max())
        max_jac = max(max_jac, np.abs(jac_dh - jac).max())
        max_rpy = max(max_rpy, np.abs(pin.rpy.rpyToMatrix(rpy) - rot).max())

        entries.append({
            "q": [float(x) for x in q],
            "position": [float(x) for x in pos],
            "rotation": [[float(x) for x in row] for row in rot],
            "rpy": [float(x) for x in rpy],
            "geometric_jacobian": [[float(x) for x in row] for row in jac],
        })

    print(f"pinocchio {pin.__version__}, {len(entries)} configurations")
    print(f"max |pinocchio FK - numpy DH FK|        = {max_fk:.3e}")
    print(f"max |pinocchio J - numpy DH J|          = {max_jac:.3e}")
    print(f"max |rpyToMatrix(matrixToRpy(R)) - R|   = {max_rpy:.3e}")
    assert max_fk <= TOL, max_fk
    assert max_jac <= TOL, max_jac
    assert max_rpy <= TOL, max_rpy

    # One configuration per line; json.dumps writes Python floats with repr (round-trip exact).
    with OUT.open("w") as f:
        f.write("[\n" + ",\n".join(json.dumps(e) for e in entries) + "\n]\n")
    print(f"wrote {OUT}")


if __name__ == "__main__":
    main()
