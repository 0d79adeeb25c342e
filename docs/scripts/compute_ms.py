#!/usr/bin/env python3
"""Fresh-process timing of every bundled job, as a user runs it (docs/benchmarks.md).

    python3 docs/scripts/compute_ms.py [TRAJTUI ...]

Runs `TRAJTUI plan JOB --json` five times per job and binary (default: the release build,
target/release/trajtui), one process each, and prints the run of median `compute_ms` with its
planning, verifying, sampling and checking times (ms) and the sample count. Several binaries
(say, one built at an older commit) are interleaved run by run, so a change of the machine's
load falls on all of them alike.
"""
import glob
import json
import os
import subprocess
import sys

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
RUNS = 5


def main():
    bins = sys.argv[1:] or [os.path.join(ROOT, "target", "release", "trajtui")]
    jobs = sorted(glob.glob(os.path.join(ROOT, "robots", "jobs", "*.toml")))
    print("%-18s %-10s %8s %8s %8s %8s %8s %8s" % (
        "job", "binary", "compute", "planning", "verify", "sampling", "checking", "samples"))
    for job in jobs:
        runs = {b: [] for b in bins}
        for _ in range(RUNS):
            for b in bins:
                out = subprocess.run([b, "plan", job, "--json"], capture_output=True,
                                     text=True, check=False, cwd=ROOT)
                runs[b].append(json.loads(out.stdout))
        for i, b in enumerate(bins):
            r = sorted(runs[b], key=lambda d: d["compute_ms"])[RUNS // 2]
            t = r["timings"]
            print("%-18s %-10s %8.1f %8.1f %8.1f %8s %8s %8d" % (
                os.path.basename(job)[:-5], "#%d" % i, r["compute_ms"], t["planning_ms"],
                t["verifying_ms"], "%.1f" % t["sampling_ms"] if "sampling_ms" in t else "-",
                "%.1f" % t["checking_ms"] if "checking_ms" in t else "-", r["samples"]))


if __name__ == "__main__":
    main()
