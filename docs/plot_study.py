#!/usr/bin/env python3
"""Figures like Liu, Pang & Shang 2018 (Figures 4-9) from an aftc-sim run directory.

Usage: python3 docs/plot_study.py RUN_DIR [--out FIG_DIR]

RUN_DIR is what `aftc-sim --out RUN_DIR` writes: report.json plus one CSV per case. Writes into
FIG_DIR (default RUN_DIR) and prints the paths of the files written, one per line:

  fault_estimation.png  Fig. 4/7: (a) true fault f and estimate f_hat, front and rear (II_fault);
                        (b) estimation error f - f_hat.
  responses.png         Fig. 5/8: zs'', phi'', front/rear suspension deflection and tire dynamic
                        load for Controller I/II without fault (I_nofault), Controller I with fault
                        (I_fault), Controller II with fault (II_fault), and passive (passive_nofault,
                        thin grey) when present.
  control_forces.png    Fig. 6/9: front and rear uN, uC and total u for II_fault.

Cases that are missing are left out (a figure whose cases are all missing is not written); the run
fails only when none of the figures can be drawn. Exit codes: 0 ok, 2 bad input (no report.json,
malformed report or CSV, no usable case), 1 environment problem (matplotlib missing).
Needs python3 with matplotlib and numpy (Debian: python3-matplotlib); no other dependency.
"""

import argparse
import csv
import json
import math
import os
import sys

EXIT_INPUT = 2

# Long runs are reduced to this many min/max buckets per curve (peaks kept); 10 s at 1 kHz is
# plotted point by point.
MAX_BUCKETS = 4000


class InputError(Exception):
    """Bad or missing input: message for the user, exit code 2."""


def warn(msg):
    print("plot_study: warning: " + msg, file=sys.stderr)


def import_matplotlib():
    """Import matplotlib (Agg). If this interpreter lacks it (e.g. a pyenv python3 ahead of Debian's
    on PATH), re-run the script once with /usr/bin/python3, where python3-matplotlib lives."""
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        import numpy as np
        return plt, np
    except ImportError as e:
        system = "/usr/bin/python3"
        here = os.path.realpath(sys.executable or "")
        if (os.environ.get("AFTC_PLOT_REEXEC") != "1" and os.path.exists(system)
                and os.path.realpath(system) != here):
            os.environ["AFTC_PLOT_REEXEC"] = "1"
            sys.stdout.flush()
            sys.stderr.flush()
            # sys.argv[0]: the script that was run (plot_compare.py imports this function too).
            os.execv(system, [system, os.path.abspath(sys.argv[0])] + sys.argv[1:])
        print("plot: error: cannot import matplotlib/numpy with %s (%s); install Debian's "
              "python3-matplotlib and run with /usr/bin/python3" % (sys.executable, e), file=sys.stderr)
        sys.exit(1)


# --------------------------------------------------------------------------------------------
# Input


def load_report(run_dir):
    path = os.path.join(run_dir, "report.json")
    if not os.path.isdir(run_dir):
        raise InputError("run directory %s does not exist" % run_dir)
    if not os.path.isfile(path):
        raise InputError("%s not found: RUN_DIR must be an aftc-sim run directory (aftc-sim --out DIR)" % path)
    try:
        with open(path, encoding="utf-8") as fh:
            report = json.load(fh)
    except (OSError, UnicodeDecodeError, ValueError) as e:
        raise InputError("%s is not valid JSON: %s" % (path, e))
    if not isinstance(report, dict):
        raise InputError("%s: expected a JSON object at the top level" % path)
    cases = report.get("cases", [])
    if not isinstance(cases, list):
        raise InputError("%s: 'cases' must be a list" % path)
    return report


def read_csv(path, columns):
    """Columns (name -> list of float) from an aftc-sim CSV. A torn last line (wrong field count or
    unparsable number, e.g. the writer was interrupted) is skipped with a warning; any other bad
    line is an error. Missing needed columns are an error."""
    try:
        fh = open(path, newline="", encoding="utf-8")
    except OSError as e:
        raise InputError("cannot open %s: %s" % (path, e))
    with fh:
        reader = csv.reader(fh)
        try:
            header = next(reader)
        except StopIteration:
            raise InputError("%s is empty (no header line)" % path)
        except (csv.Error, UnicodeDecodeError) as e:
            raise InputError("%s: unreadable header: %s" % (path, e))
        header = [h.strip() for h in header]
        missing = [c for c in columns if c not in header]
        if missing:
            raise InputError("%s lacks column(s) %s (header: %s)" % (path, ", ".join(missing), ",".join(header)))
        idx = [header.index(c) for c in columns]
        out = [[] for _ in columns]
        bad = None  # (line number, reason) of the last bad line seen; only allowed at the end
        try:
            for row in reader:
                line = reader.line_num
                if not row:
                    continue
                if bad is not None:
                    raise InputError("%s line %d is malformed (%s)" % (path, bad[0], bad[1]))
                if len(row) != len(header):
                    bad = (line, "%d fields, header has %d" % (len(row), len(header)))
                    continue
                try:
                    vals = [float(row[i]) for i in idx]
                except ValueError as e:
                    bad = (line, str(e))
                    continue
                for lst, v in zip(out, vals):
                    lst.append(v)
        except (csv.Error, UnicodeDecodeError) as e:
            raise InputError("%s is malformed near line %d: %s" % (path, reader.line_num, e))
        if bad is not None:
            warn("%s: skipping torn last line %d (%s)" % (path, bad[0], bad[1]))
    if not out[0]:
        raise InputError("%s has a header but no data rows" % path)
    return dict(zip(columns, out))


RESPONSE_COLS = ["zs_ddot", "phi_ddot", "defl_f", "defl_r", "tire_load_f", "tire_load_r"]
FAULT_COLS = ["f_f", "f_r", "fhat_f", "fhat_r", "detected"]
FORCE_COLS = ["uN_f", "uN_r", "uC_f", "uC_r", "u_f", "u_r", "compensation_on"]
ALL_COLS = ["t"] + RESPONSE_COLS + FAULT_COLS + FORCE_COLS


def load_cases(run_dir, report, wanted):
    """name -> {"data": columns, "status": str} for each wanted case whose CSV exists."""
    listed = {}
    for c in report.get("cases", []):
        if isinstance(c, dict) and isinstance(c.get("name"), str):
            listed[c["name"]] = c
    cases, missing = {}, []
    for name, fallback_for in wanted:
        if fallback_for and fallback_for in cases:
            continue  # only needed when the preferred case is missing
        entry = listed.get(name, {})
        csv_name = entry.get("csv") if isinstance(entry.get("csv"), str) else name + ".csv"
        path = os.path.join(run_dir, csv_name)
        if not os.path.isfile(path):
            why = "listed in report.json but" if name in listed else "not in report.json and"
            warn("case %s: %s %s is missing; leaving it out" % (name, why, path))
            missing.append(path)
            continue
        status = entry.get("status", "ok")
        if status != "ok":
            warn("case %s has status '%s' in report.json; plotting the samples it wrote" % (name, status))
        cases[name] = {"data": read_csv(path, ALL_COLS), "status": status}
    return cases, missing


# --------------------------------------------------------------------------------------------
# Plotting helpers


def decimate(np, t, y, buckets=MAX_BUCKETS):
    """Min/max decimation: keeps every peak of y at plotting resolution."""
    n = len(t)
    if n <= 2 * buckets:
        return t, y
    size = n // buckets
    m = size * buckets
    tb = t[:m].reshape(buckets, size)
    yb = y[:m].reshape(buckets, size)
    # NaN-safe: a failed case may end early but its CSV holds only finite values; still guard.
    imin = np.nanargmin(np.where(np.isnan(yb), np.inf, yb), axis=1)
    imax = np.nanargmax(np.where(np.isnan(yb), -np.inf, yb), axis=1)
    first = np.minimum(imin, imax)
    second = np.maximum(imin, imax)
    rows = np.arange(buckets)
    tt = np.column_stack([tb[rows, first], tb[rows, second]]).ravel()
    yy = np.column_stack([yb[rows, first], yb[rows, second]]).ravel()
    if m < n:
        tt = np.concatenate([tt, t[m:]])
        yy = np.concatenate([yy, y[m:]])
    return tt, yy


def intervals(t, flag):
    """[(t_start, t_end)] where flag > 0.5."""
    out, start = [], None
    for ti, fi in zip(t, flag):
        on = fi > 0.5
        if on and start is None:
            start = ti
        elif not on and start is not None:
            out.append((start, ti))
            start = None
    if start is not None:
        out.append((start, t[-1]))
    return out


def title_line(report):
    scen = report.get("scenario", "?")
    parts = [str(scen)]
    road = report.get("road") if isinstance(report.get("road"), dict) else {}
    if road.get("type"):
        r = "%s road" % road["type"]
        if isinstance(road.get("speed_m_s"), (int, float)):
            r += " at %.0f km/h" % (road["speed_m_s"] * 3.6)
        parts.append(r)
    mode = "time mode: %s" % report.get("time_mode", "?")
    if isinstance(report.get("rate_hz"), (int, float)):
        mode += " @ %g Hz" % report["rate_hz"]
    parts.append(mode)
    return "  |  ".join(parts)


def case_label(base, case):
    return base if case["status"] == "ok" else "%s [%s]" % (base, case["status"])


# --------------------------------------------------------------------------------------------
# Figures


def fig_fault_estimation(plt, np, report, cases, path):
    case = cases["II_fault"]
    d = case["data"]
    t = np.asarray(d["t"])
    unit = report.get("fault_unit_n")
    ylab = "fault [units of %g N]" % unit if isinstance(unit, (int, float)) else "fault [fault units]"
    fig, (ax_a, ax_b) = plt.subplots(2, 1, figsize=(9, 7.2), sharex=True)
    fig.suptitle("Fault estimation (cf. Fig. 4/7), Controller II with fault\n" + title_line(report), fontsize=10)

    curves = [("f_f", "true fault f, front", "black", "-", 2.4),
              ("f_r", "true fault f, rear", "0.55", "--", 1.6),
              ("fhat_f", "estimate $\\hat f$, front", "tab:red", "-", 1.2),
              ("fhat_r", "estimate $\\hat f$, rear", "tab:blue", ":", 1.4)]
    for col, lab, color, ls, lw in curves:
        ax_a.plot(*decimate(np, t, np.asarray(d[col])), color=color, ls=ls, lw=lw, label=lab)
    det = np.asarray(d["detected"])
    on = np.nonzero(det > 0.5)[0]
    if on.size:
        ax_a.axvline(t[on[0]], color="tab:green", lw=1, ls="-.", label="first detection (t = %.3f s)" % t[on[0]])
    ax_a.set_ylabel(ylab)
    ax_a.set_title("(a) fault and its estimate", fontsize=9, loc="left")
    ax_a.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0)
    ax_a.grid(alpha=0.3)

    for col_f, col_h, lab, color, ls in [("f_f", "fhat_f", "front", "tab:red", "-"),
                                         ("f_r", "fhat_r", "rear", "tab:blue", ":")]:
        err = np.asarray(d[col_f]) - np.asarray(d[col_h])
        ax_b.plot(*decimate(np, t, err), color=color, ls=ls, lw=1.2,
                  label="%s: max |e| = %.3g" % (lab, float(np.nanmax(np.abs(err)))))
    ax_b.axhline(0, color="0.6", lw=0.6)
    ax_b.set_ylabel("error $f - \\hat f$ [units]")
    ax_b.set_xlabel("time t [s]")
    fe = None
    for c in report.get("cases", []):
        if isinstance(c, dict) and c.get("name") == "II_fault":
            fe = c.get("fault_estimation")
    sub = "(b) estimation error"
    if isinstance(fe, dict) and isinstance(fe.get("front"), dict):
        fr = fe["front"]
        try:
            sub += "   (front: RMS f = %.4g, RMS $\\hat f$ = %.4g, RMS error = %.3g = %.2f%% of RMS f)" % (
                fr["rms_true"], fr["rms_estimate"], fr["rms_error"], fr["error_percent_of_rms"])
        except (KeyError, TypeError):
            pass
    ax_b.set_title(sub, fontsize=9, loc="left")
    ax_b.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0)
    ax_b.grid(alpha=0.3)
    ax_b.set_xlim(t[0], t[-1])
    fig.tight_layout()
    fig.savefig(path, dpi=110, bbox_inches="tight")
    plt.close(fig)


RESPONSE_PANELS = [
    ("zs_ddot", "(a) vertical acceleration", "$\\ddot z_s$ [m/s$^2$]"),
    ("phi_ddot", "(b) pitch angular acceleration", "$\\ddot\\varphi$ [rad/s$^2$]"),
    ("defl_f", "(c) front suspension deflection", "$\\Delta y_f$ [m]"),
    ("defl_r", "(d) rear suspension deflection", "$\\Delta y_r$ [m]"),
    ("tire_load_f", "(e) front tire dynamic load", "$F_{tf}$ [N]"),
    ("tire_load_r", "(f) rear tire dynamic load", "$F_{tr}$ [N]"),
]


def fig_responses(plt, np, report, cases, path):
    # (case names in order of preference, label, style); drawn in this order (passive underneath).
    series = [
        (["passive_nofault"], "passive (no fault)", dict(color="0.6", lw=0.7, ls="-", zorder=1)),
        (["I_nofault", "II_nofault"], "Controller I/II without fault", dict(color="black", lw=1.5, ls="-", zorder=2)),
        (["I_fault"], "Controller I with fault", dict(color="tab:red", lw=1.1, ls="--", zorder=3)),
        (["II_fault"], "Controller II with fault", dict(color="tab:blue", lw=1.1, ls="-.", zorder=4)),
    ]
    fig, axes = plt.subplots(3, 2, figsize=(12, 9.5), sharex=True)
    fig.suptitle("Vehicle performance responses (cf. Fig. 5/8)\n" + title_line(report), fontsize=10)
    fault_case = cases.get("II_fault") or cases.get("I_fault")
    fault_spans = []
    if fault_case:
        d = fault_case["data"]
        active = [1.0 if (abs(a) > 0 or abs(b) > 0) else 0.0 for a, b in zip(d["f_f"], d["f_r"])]
        fault_spans = intervals(d["t"], active)
    handles, labels = [], []
    tmin, tmax = math.inf, -math.inf
    for ax, (col, title, ylab) in zip(axes.ravel(), RESPONSE_PANELS):
        for i, (s, e) in enumerate(fault_spans):
            h = ax.axvspan(s, e, color="gold", alpha=0.12, lw=0, zorder=0)
            if ax is axes[0, 0] and i == 0:
                handles.append(h)
                labels.append("fault active")
        for names, lab, style in series:
            name = next((n for n in names if n in cases), None)
            if name is None:
                continue
            d = cases[name]["data"]
            t = np.asarray(d["t"])
            tmin, tmax = min(tmin, t[0]), max(tmax, t[-1])
            (h,) = ax.plot(*decimate(np, t, np.asarray(d[col])), label=case_label(lab, cases[name]), **style)
            if ax is axes[0, 0]:
                handles.append(h)
                labels.append(h.get_label() + ("" if name == names[0] else " (%s)" % name))
        ax.set_title(title, fontsize=9, loc="left")
        ax.set_ylabel(ylab)
        ax.grid(alpha=0.3)
    for ax in axes[-1]:
        ax.set_xlabel("time t [s]")
    axes[0, 0].set_xlim(tmin, tmax)
    fig.legend(handles, labels, loc="lower center", ncol=len(handles), fontsize=9, frameon=False)
    fig.tight_layout(rect=(0, 0.04, 1, 1))
    fig.savefig(path, dpi=110, bbox_inches="tight")
    plt.close(fig)


def fig_control_forces(plt, np, report, cases, path):
    case = cases["II_fault"]
    d = case["data"]
    t = np.asarray(d["t"])
    fig, axes = plt.subplots(2, 1, figsize=(9, 7.2), sharex=True)
    fig.suptitle("Control forces of Controller II with fault (cf. Fig. 6/9)\n" + title_line(report), fontsize=10)
    spans = intervals(d["t"], d["compensation_on"])
    for ax, side, title in [(axes[0], "f", "(a) front wheel"), (axes[1], "r", "(b) rear wheel")]:
        for i, (s, e) in enumerate(spans):
            ax.axvspan(s, e, color="tab:green", alpha=0.08, lw=0, zorder=0,
                       label="compensation on" if i == 0 else None)
        ax.plot(*decimate(np, t, np.asarray(d["uN_" + side])), color="tab:blue", lw=1.0, ls="-",
                label="$u_N$ (H$\\infty$ output feedback)", zorder=2)
        ax.plot(*decimate(np, t, np.asarray(d["uC_" + side])), color="tab:red", lw=1.4, ls="--",
                label="$u_C$ (fault compensation)", zorder=3)
        ax.plot(*decimate(np, t, np.asarray(d["u_" + side])), color="black", lw=0.9, ls="-",
                label="$u = u_N + u_C$ (total command)", zorder=4)
        ax.axhline(0, color="0.6", lw=0.6)
        ax.set_title(title, fontsize=9, loc="left")
        ax.set_ylabel("$u_%s$ [N]" % side)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0)
    axes[1].set_xlabel("time t [s]")
    axes[1].set_xlim(t[0], t[-1])
    fig.tight_layout()
    fig.savefig(path, dpi=110, bbox_inches="tight")
    plt.close(fig)


# --------------------------------------------------------------------------------------------


def main(argv):
    ap = argparse.ArgumentParser(description="Figures like the paper's Figures 4-9 from an aftc-sim run directory.")
    ap.add_argument("run_dir", metavar="RUN_DIR", help="aftc-sim run directory (report.json + case CSVs)")
    ap.add_argument("--out", metavar="FIG_DIR", help="where to write the PNGs (default: RUN_DIR)")
    args = ap.parse_args(argv)
    plt, np = import_matplotlib()

    run_dir = args.run_dir
    out_dir = args.out or run_dir
    report = load_report(run_dir)
    # (case, preferred case it stands in for): II_nofault is drawn only if I_nofault is missing.
    wanted = [("I_nofault", None), ("II_nofault", "I_nofault"), ("I_fault", None), ("II_fault", None),
              ("passive_nofault", None)]
    cases, missing = load_cases(run_dir, report, wanted)

    plan = []
    if "II_fault" in cases:
        plan.append(("fault_estimation.png", fig_fault_estimation))
    else:
        warn("no II_fault case: skipping fault_estimation.png and control_forces.png")
    if any(n in cases for n in ("I_nofault", "II_nofault", "I_fault", "II_fault")):
        plan.append(("responses.png", fig_responses))
    if "II_fault" in cases:
        plan.append(("control_forces.png", fig_control_forces))
    if not plan:
        raise InputError("none of the needed cases has a CSV in %s (looked for %s)" % (
            run_dir, ", ".join(os.path.basename(m) for m in missing if not m.endswith("passive_nofault.csv"))))
    try:
        os.makedirs(out_dir, exist_ok=True)
    except OSError as e:
        raise InputError("cannot create output directory %s: %s" % (out_dir, e))
    written = []
    for fname, fn in plan:
        path = os.path.join(out_dir, fname)
        fn(plt, np, report, cases, path)
        written.append(path)
    for p in written:
        print(p)
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main(sys.argv[1:]))
    except InputError as e:
        print("plot_study: error: %s" % e, file=sys.stderr)
        sys.exit(EXIT_INPUT)
