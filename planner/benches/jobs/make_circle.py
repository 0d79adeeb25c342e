#!/usr/bin/env python3
"""Writes scorbot-circle-200.toml: the benchmark job of the solid-ground issue, section 4 --
200 waypoints on a circle of radius 0.35 m at z = 0.4 m about the Scorbot's base axis, blend
radius 0.005 m, the Table 6.2 process limits per axis. Run from this folder."""
import math

N, R, Z = 200, 0.35, 0.4
lines = [
    "# Benchmark job (written by make_circle.py): 200 waypoints on a circle of radius 0.35 m at",
    "# z = 0.4 m about the Scorbot's base axis, blends of 0.005 m, Table 6.2 limits per axis.",
    'robot = "../../../robots/scorbot.toml"',
    'planner = "lswb"',
    "sample_rate = 2000.0",
    "",
    "[limits.cartesian]",
    "velocity = 0.37",
    "acceleration = 0.89",
    "jerk = 4.45",
    "norm = false",
]
for k in range(N):
    a = 2.0 * math.pi * k / N
    lines += [
        "",
        "[[waypoints]]",
        f"position = [{R * math.cos(a):.6f}, {R * math.sin(a):.6f}, {Z}]",
    ]
    if 0 < k < N - 1:
        lines.append("blend = 0.005")
open("scorbot-circle-200.toml", "w").write("\n".join(lines) + "\n")
