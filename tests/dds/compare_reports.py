#!/usr/bin/env python3
"""Compares the per-case figures of two report.json files (aftc-sim vs a run over DDS).

Usage: compare_reports.py A B [REL_TOL] [--skip KEY]... Exits 1 listing every number that
differs by more than REL_TOL relative (default 1e-12; 0 demands bit-for-bit equality), every
value whose JSON type differs (NaN is written as null: null matches only null) and every key
that one report has and the other lacks; keys named by --skip are not compared (e.g. isolation,
for a controller that does not isolate)."""
import json
import sys

SKIP = {"elapsed_s", "integrator_steps", "csv", "status"}


def kind(v):
    """The JSON type of v: null, bool, number, string, list or object."""
    if v is None:
        return "null"
    if isinstance(v, bool):
        return "bool"
    if isinstance(v, (int, float)):
        return "number"
    if isinstance(v, str):
        return "string"
    return "list" if isinstance(v, list) else "object"


def walk(a, b, path, tol, out):
    if kind(a) != kind(b):  # NaN is written as null: null must match null, never a number
        out.append(f"{path}: {a!r} ({kind(a)}) vs {b!r} ({kind(b)})")
    elif isinstance(a, dict):
        for k, v in a.items():
            if k in SKIP:
                continue
            if k not in b:
                out.append(f"{path}.{k}: missing in the second report")
                continue
            walk(v, b[k], f"{path}.{k}", tol, out)
        for k in b:
            if k not in a and k not in SKIP:
                out.append(f"{path}.{k}: missing in the first report")
    elif isinstance(a, list):
        if len(a) != len(b):
            out.append(f"{path}: {len(a)} vs {len(b)} entries")
        for i, (x, y) in enumerate(zip(a, b)):
            walk(x, y, f"{path}[{i}]", tol, out)
    elif kind(a) == "number":
        diff = abs(a - b)
        if diff > tol * max(abs(a), abs(b)) and not (tol == 0 and diff == 0):
            out.append(f"{path}: {a!r} vs {b!r} (relative {diff / max(abs(a), 1e-300):.3g})")
    elif a != b:  # null, bool, string
        out.append(f"{path}: {a!r} vs {b!r}")


def main():
    if len(sys.argv) < 3:
        print(__doc__)
        return 2
    args = sys.argv[1:]
    while "--skip" in args:
        i = args.index("--skip")
        SKIP.add(args[i + 1])
        del args[i:i + 2]
    a = json.load(open(args[0]))
    b = json.load(open(args[1]))
    tol = float(args[2]) if len(args) > 2 else 1e-12
    out = []
    walk(a["cases"], b["cases"], "cases", tol, out)
    for line in out[:40]:
        print(line)
    if out:
        print(f"{len(out)} difference(s) above {tol}")
        return 1
    print(f"reports agree ({len(a['cases'])} cases, tolerance {tol})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
