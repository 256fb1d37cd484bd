#!/usr/bin/env python3
"""|zs''/zr| against frequency for every design of an `aftc-design --compare` run.

Usage: python3 docs/plot_compare.py COMPARE_DIR [--out FIG_DIR]

COMPARE_DIR is what `aftc-design --compare --out COMPARE_DIR` writes: frequency_response.csv
(column frequency_hz, then one column per design: |zs''/zr| in 1/s^2, the same road height on both
wheels) and compare.json. Writes FIG_DIR/body_acceleration_gain.png (default FIG_DIR =
COMPARE_DIR): the gains on log axes, and the same gains weighted by ISO 2631-1 Wk (what the
comfort figure integrates), and prints its path. Exit codes: 0 ok, 2 bad input, 1 matplotlib missing.
"""

import argparse
import csv
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from plot_study import import_matplotlib  # noqa: E402  (re-runs this script with Debian's python)


def wk_gain(f):
    """|Wk(j 2 pi f)| of ISO 2631-1 (the four sections of common/model/include/aftc/model/iso2631_impl.hpp)."""
    s = complex(0.0, 2 * math.pi * f)
    w = [2 * math.pi * x for x in (0.4, 100.0, 12.5, 12.5, 2.37, 3.35)]
    h = s * s / (s * s + math.sqrt(2) * w[0] * s + w[0] ** 2)
    h *= w[1] ** 2 / (s * s + math.sqrt(2) * w[1] * s + w[1] ** 2)
    h *= (w[3] ** 2 / w[2] * s + w[3] ** 2) / (s * s + w[3] / 0.63 * s + w[3] ** 2)
    h *= (s * s + w[4] / 0.91 * s + w[4] ** 2) / (s * s + w[5] / 0.91 * s + w[5] ** 2)
    return abs(h)


def read_csv(path):
    try:
        with open(path, newline="") as f:
            rows = list(csv.reader(f))
    except OSError as e:
        raise SystemExit2("cannot read %s (%s): is this an aftc-design --compare directory?" % (path, e))
    if len(rows) < 3 or rows[0][0] != "frequency_hz" or len(rows[0]) < 2:
        raise SystemExit2("%s: expected a header 'frequency_hz,<design>...' and data rows" % path)
    names = rows[0][1:]
    try:
        data = [[float(x) for x in r] for r in rows[1:] if r]
    except ValueError as e:
        raise SystemExit2("%s: not a number (%s)" % (path, e))
    if any(len(r) != len(names) + 1 for r in data):
        raise SystemExit2("%s: rows of different lengths" % path)
    return names, data


class SystemExit2(Exception):
    pass


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("compare_dir")
    parser.add_argument("--out", default=None)
    args = parser.parse_args(argv)
    try:
        names, data = read_csv(os.path.join(args.compare_dir, "frequency_response.csv"))
    except SystemExit2 as e:
        print("plot_compare: error: %s" % e, file=sys.stderr)
        return 2
    plt, _ = import_matplotlib()
    out_dir = args.out or args.compare_dir
    os.makedirs(out_dir, exist_ok=True)
    freq = [r[0] for r in data]
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.5))
    for k, name in enumerate(names):
        gain = [r[k + 1] for r in data]
        style = {"color": "0.5", "lw": 2.5} if name == "passive" else {"lw": 1.5}
        axes[0].loglog(freq, gain, label=name, **style)
        axes[1].loglog(freq, [g * wk_gain(f) for f, g in zip(freq, gain)], label=name, **style)
    axes[0].set_title("|zs''/zr| (same road on both wheels)")
    axes[1].set_title("Wk-weighted |zs''/zr| (ISO 2631-1)")
    for ax in axes:
        ax.set_xlabel("frequency [Hz]")
        ax.set_ylabel("[1/s^2]")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend()
    fig.tight_layout()
    path = os.path.join(out_dir, "body_acceleration_gain.png")
    fig.savefig(path, dpi=110)
    print(path)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
