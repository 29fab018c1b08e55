#!/usr/bin/env python3
"""Validates ccert report.json files against reports/report.schema.json, plus the invariants
JSON Schema cannot express (array lengths that must agree, an overall verdict that its
analyses must support).

Usage: validate-report.py [--schema SCHEMA] REPORT.json...
Exit codes: 0 every report is valid, 1 some report is invalid (each error printed as
"FILE: /json/pointer: message"), 2 bad usage, unreadable file or broken schema.
Needs python3-jsonschema (4.x, Debian package).
"""

import argparse
import json
import pathlib
import sys

import jsonschema

DEFAULT_SCHEMA = pathlib.Path(__file__).resolve().parent.parent / "reports" / "report.schema.json"
CERTIFIED = {"certified", "certified_with_asb"}


def reject_constant(name):
    raise ValueError(f"{name} is not JSON (report.json spells non-finite numbers as strings)")


def pointer(path):
    return "/" + "/".join(str(p) for p in path)


def invariant_errors(report):
    """Cross-field rules; only called on a report that satisfies the schema."""
    errors = []
    for i, a in enumerate(report["analyses"]):
        w = a.get("witness")
        if w is not None:
            at = f"/analyses/{i}/witness"
            # A joint witness has one control array, a pair witness one per joint.
            controls = [k for k in w if k.startswith("controls_")]
            for key in controls:
                if len(w["states"]) != len(w[key]) + 1:
                    errors.append((at, f"states must hold one more entry than {key}"))
            if not controls:
                errors.append((at, "a witness without controls"))
            for key, index in (("initial_state", 0), ("final_state", -1)):
                state = {k: w["states"][index][k] for k in w[key]}
                if state != w[key]:
                    errors.append((f"{at}/{key}", f"differs from states[{index}]"))
        p = a.get("phase_plane")
        if p is not None:
            n = len(p["q_rad"])
            if len(p["qd_lower_rad_per_s"]) != n or len(p["qd_upper_rad_per_s"]) != n:
                errors.append((f"/analyses/{i}/phase_plane",
                               "q_rad, qd_lower_rad_per_s and qd_upper_rad_per_s differ in length"))
    verdict = report["verdict"]
    if verdict in CERTIFIED:
        if report["not_analysed"]:
            errors.append(("/verdict", f"{verdict} with constraint rows not analysed"))
        if verdict == "certified":
            for i, a in enumerate(report["analyses"]):
                if a["verdict"] != "certified":
                    errors.append(("/verdict", f"{verdict} but analyses/{i} is {a['verdict']}"))
        else:
            # The verified ASB covers what compatibility could not prove (a conflict, an
            # unproved set); an invalid constraint, or one whose validity is undecided, it
            # does not.
            if not any(a.get("kind") == "asb" and a["verdict"] == "certified_with_asb"
                       for a in report["analyses"]):
                errors.append(("/verdict", f"{verdict} but no asb analysis verified the ASB"))
            for i, a in enumerate(report["analyses"]):
                if a["verdict"] == "invalid":
                    errors.append(("/verdict", f"{verdict} but analyses/{i} is invalid"))
                if a.get("kind") == "validity" and a["verdict"] == "inconclusive":
                    errors.append(("/verdict",
                                   f"{verdict} but analyses/{i}'s validity is inconclusive"))
    return errors


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--schema", type=pathlib.Path, default=DEFAULT_SCHEMA)
    parser.add_argument("reports", nargs="+", type=pathlib.Path)
    args = parser.parse_args()
    try:
        schema = json.loads(args.schema.read_text(encoding="utf-8"))
        jsonschema.Draft202012Validator.check_schema(schema)
    except (OSError, ValueError, jsonschema.SchemaError) as e:
        print(f"{args.schema}: broken schema: {e}", file=sys.stderr)
        return 2
    validator = jsonschema.Draft202012Validator(schema)
    status = 0
    for path in args.reports:
        try:
            report = json.loads(path.read_text(encoding="utf-8"), parse_constant=reject_constant)
        except (OSError, ValueError) as e:
            print(f"{path}: cannot read: {e}", file=sys.stderr)
            return 2
        errors = sorted((pointer(e.absolute_path), e.message) for e in validator.iter_errors(report))
        if not errors:
            errors = invariant_errors(report)
        for where, message in errors:
            print(f"{path}: {where}: {message}")
        status = status or (1 if errors else 0)
    return status


if __name__ == "__main__":
    sys.exit(main())
