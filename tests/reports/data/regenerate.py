#!/usr/bin/env python3
"""Regenerates the HTML-report test fixture from a real `ccert check` run of case study 2.

    python3 tests/reports/data/regenerate.py [PATH/TO/ccert]    (from the repository root)

Writes tests/reports/data/case_study_2_naive.report.json (compact JSON). Until report.json
carries the per-joint fields "kind", "joint" and "phase_plane" (announced for issue 5), this
script adds them by hand from the case file, following the announced spec; fields ccert
already writes are kept as they are.
"""
import json
import os
import subprocess
import sys
import tempfile

import yaml

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..", ".."))
CASE = "cases/02_case_study_2_naive.yaml"
OUT = os.path.join(ROOT, "tests", "reports", "data", "case_study_2_naive.report.json")
GRID = 201  # phase-plane grid points over the position limits


def limits_of(case):
    lim = case["limits"]
    pos, vel, acc = lim.get("position"), lim.get("velocity"), lim.get("acceleration")
    jerk = lim.get("jerk")
    sym = lambda v: (None, None) if v is None else (-float(v), float(v))
    qd, qdd, qddd = sym(vel), sym(acc), sym(jerk)
    return {
        "q_min_rad": None if pos is None else float(pos["min"]),
        "q_max_rad": None if pos is None else float(pos["max"]),
        "qd_min_rad_per_s": qd[0], "qd_max_rad_per_s": qd[1],
        "qdd_min_rad_per_s2": qdd[0], "qdd_max_rad_per_s2": qdd[1],
        "qddd_min_rad_per_s3": qddd[0], "qddd_max_rad_per_s3": qddd[1],
    }


def phase_plane(l, dt):
    # {F_P, F_V, F_A} at the velocity level (DESIGN.md §2), q̈ = 0: every lower bound on u
    # below every upper one. Only F_P against F_A binds inside the limits:
    #   q̇ <= (q_M - q)/dt + |q̈_m| dt   and   q̇ >= (q_m - q)/dt - q̈_M dt.
    qs, lo, hi = [], [], []
    for i in range(GRID):
        q = l["q_min_rad"] + (l["q_max_rad"] - l["q_min_rad"]) * i / (GRID - 1)
        upper = min(l["qd_max_rad_per_s"], (l["q_max_rad"] - q) / dt - l["qdd_min_rad_per_s2"] * dt)
        lower = max(l["qd_min_rad_per_s"], (l["q_min_rad"] - q) / dt - l["qdd_max_rad_per_s2"] * dt)
        qs.append(q)
        lo.append(lower if lower <= upper else None)
        hi.append(upper if lower <= upper else None)
    return {"evidence": "sampled", "qdd_rad_per_s2": 0.0, "q_rad": qs,
            "qd_lower_rad_per_s": lo, "qd_upper_rad_per_s": hi}


def main():
    ccert = sys.argv[1] if len(sys.argv) > 1 else os.path.join(ROOT, "build", "bin", "ccert")
    with open(os.path.join(ROOT, CASE)) as f:
        case = yaml.safe_load(f)
    builtins = sorted(c["builtin"] for c in case["control_constraints"])
    if builtins != ["F_A", "F_P", "F_V"]:
        sys.exit(f"phase_plane below is derived for {{F_P, F_V, F_A}}, the case has {builtins}")
    with tempfile.TemporaryDirectory() as tmp:
        rc = subprocess.run([ccert, "check", CASE, "--report-dir", tmp, "--time-budget", "20"],
                            cwd=ROOT, stdout=subprocess.DEVNULL).returncode
        if rc != 1:
            sys.exit(f"ccert check exited {rc}, expected 1 (a finding)")
        with open(os.path.join(tmp, "report.json")) as f:
            report = json.load(f)
    dt = float(case["control"]["dt"])
    limits = limits_of(case)
    for a in report["analyses"]:
        joint = a["name"][len("joint_compatibility("):-1]
        a.setdefault("kind", "joint_compatibility")
        a.setdefault("joint", {"name": joint, "dt_s": dt, "limits": limits})
        a.setdefault("phase_plane", phase_plane(limits, dt))
    with open(OUT, "w") as f:
        json.dump(report, f, separators=(",", ":"), ensure_ascii=False)
        f.write("\n")


if __name__ == "__main__":
    main()
