#!/usr/bin/env python3
"""Outages in a recorded real-time run (a run directory's case CSV, written by aftc-supervisor run):
stretches where the controller had no fresh fault estimate (observer lost) and where the plant got
no command (controller lost), with the degraded-mode rules checked on every sample.

  outages.py check CSV [--samples N] [--min-estimate-outages K] [--min-command-outages K]
      asserts the rules (exit 1 with the reason if one fails) and prints each outage
  outages.py report CSV --events EVENTS.json
      a Markdown table of each injected event (from the soak benchmark) and its outage, then a
      JSON line of totals (samples, lost, late commands, worst detection and recovery)

Rules (README, degraded modes), in loop periods:
  - a command the controller sent never uses an estimate older than STALE periods with compensation:
    from the first such sample on it is Controller I only (estimate_valid 0, uC 0);
  - after an estimate outage, compensation resumes only after SETTLE consecutive fresh estimates,
    and with a settled estimate (|f_hat - f| < 10 % of |f|, when a fault is applied);
  - after SAFE periods without a command the plant applies zero force.
"""
import argparse
import bisect
import csv
import json
import sys

# The components' settings (deploy/config/components.yaml); --stale/--settle/--safe for others.
STALE, SETTLE, SAFE = 4, 500, 5


def load(path):
    rows = []
    with open(path) as f:
        reader = csv.reader(f)
        header = next(reader)
        for r in reader:
            if len(r) == len(header):  # a torn last line (killed recorder) is dropped
                rows.append(dict(zip(header, r)))
    return rows


def I(r, c):
    return int(r[c])


def F(r, c):
    return float(r[c])


def stretches(rows, starts, goes_on):
    """[(first, end)) index ranges that begin at a row where starts(row) and last while goes_on(row)."""
    out, i = [], 0
    while i < len(rows):
        if starts(rows[i]):
            j = i + 1
            while j < len(rows) and goes_on(rows[j]):
                j += 1
            out.append((i, j))
            i = j
        else:
            i += 1
    return out


def estimate_outages(rows):
    """Ranges where the commands sent used estimates older than STALE (held commands in between)."""
    stale = lambda r: I(r, "estimate_age") > STALE
    return stretches(rows, lambda r: stale(r) and not I(r, "command_late"),
                     lambda r: stale(r) or I(r, "command_late"))


def command_outages(rows):
    """Ranges of consecutive periods without a fresh command."""
    late = lambda r: I(r, "command_late")
    return stretches(rows, late, late)


def resumption(rows, end):
    """Index where compensation came back after an estimate outage ending at `end`, or None."""
    return next((k for k in range(end, len(rows)) if I(rows[k], "compensation_on")), None)


def check(rows, min_estimate_outages, min_command_outages):
    stale = [r for r in rows if not I(r, "command_late") and I(r, "estimate_age") > STALE]
    bad = [r["t"] for r in stale if I(r, "estimate_valid") or I(r, "compensation_on") or F(r, "uC_f") or F(r, "uC_r")]
    assert not bad, f"compensation from an estimate older than {STALE} periods at t = {bad[:5]}"
    lasting = [(a, b) for a, b in estimate_outages(rows) if b - a > 100]
    assert len(lasting) >= min_estimate_outages, f"expected {min_estimate_outages} observer outages, found {lasting}"
    for a, b in lasting:
        back = resumption(rows, b)
        assert back is not None, f"compensation never resumed after the outage at t = {rows[a]['t']}"
        # The estimates came back after the last sample known to have a stale one: held (late)
        # commands at the end of an outage carry the old estimate's age, while the controller's
        # own (late) answers to those samples may already have counted as fresh.
        b = 1 + max(k for k in range(a, b) if I(rows[k], "estimate_age") > STALE and not I(rows[k], "command_late"))
        assert back - b >= SETTLE, f"compensation resumed {back - b} samples after the estimates came back"
        f = max(abs(F(rows[back], "f_f")), abs(F(rows[back], "f_r")))
        err = max(abs(F(rows[back], "fhat_f") - F(rows[back], "f_f")), abs(F(rows[back], "fhat_r") - F(rows[back], "f_r")))
        assert f == 0 or err < 0.1 * f, f"resumed with an unsettled estimate (error {err:.3f} units of {f:.3f})"
        print(f"observer outage t = {rows[a]['t']}..{rows[b - 1]['t']} s: Controller I from the first sample with an "
              f"estimate older than {STALE} periods; compensation back {back - b} samples after fresh estimates "
              f"(estimate error {err:.3f} units)")
    for a, b in command_outages(rows):
        for k in range(a, b):
            want = (k - a + 1) >= SAFE
            assert I(rows[k], "command_missing") == want, \
                f"t = {rows[k]['t']}: {k - a + 1} periods without a command, safe state {rows[k]['command_missing']}"
            if want:
                assert F(rows[k], "u_f") == 0 and F(rows[k], "u_r") == 0, f"t = {rows[k]['t']}: force in the safe state"
    long_ones = [(a, b) for a, b in command_outages(rows) if b - a > 300]
    assert len(long_ones) >= min_command_outages, f"expected {min_command_outages} controller outages, found {long_ones}"
    for a, b in long_ones:
        assert b < len(rows), f"the plant never followed a controller again after t = {rows[a]['t']}"
        print(f"controller outage t = {rows[a]['t']}..{rows[b - 1]['t']} s: zero force from the {SAFE}th period without "
              f"a command ({b - a} periods in all); followed the controller again at t = {rows[b]['t']}")
    late = sum(1 for r in rows if I(r, "command_late"))
    print(f"{late} late or missing commands in {len(rows)} periods")


def sim_time_at(rows, stamp_ns):
    """Simulated time of the first sample the plant published at or after the wall time stamp_ns
    (CLOCK_MONOTONIC; the recording's stamp_ns column). After the plant fell behind its schedule
    and re-anchored it, simulated time lags the wall clock: events are placed by their stamps."""
    stamps = [int(r["stamp_ns"]) for r in rows]
    i = bisect.bisect_left(stamps, stamp_ns)
    return F(rows[min(i, len(rows) - 1)], "t")


def freeze_gap(rows, stamp_kill_ns):
    """Index of the first sample after the longest pause (> 0.5 s) of the plant's stamps within
    2 s of a freeze of the plant's process, or None: a frozen plant publishes nothing."""
    stamps = [int(r["stamp_ns"]) for r in rows]
    i = max(1, bisect.bisect_left(stamps, stamp_kill_ns - 100_000_000))
    j = min(len(rows), bisect.bisect_left(stamps, stamp_kill_ns + 2_000_000_000))
    best = max(range(i, j), key=lambda k: stamps[k] - stamps[k - 1], default=None)
    return best if best is not None and stamps[best] - stamps[best - 1] > 500_000_000 else None


def event_line(rows, ks, est, cmd, e, ms, after_restart):
    """The table line of one event, the time it was noticed [ms] and the recovery [s] (None, None
    when the event left no outage in the recording)."""
    t_kill, comp, sig = e["t_kill"], e["component"], e["signal"]
    if comp in ("plant", "single"):  # the vehicle's own process frozen: a pause in the recording
        back = freeze_gap(rows, e["stamp_kill_ns"])
        if back is None:
            return f"| {t_kill:.1f} | {sig} {comp} | not seen | | | |", None, None
        first = next((k for k in range(back, len(rows)) if not I(rows[k], "command_late")), None)
        rec = after_restart(first, e) if first is not None else float("nan")
        noticed = e.get("noticed_ms")
        seen = (f"{noticed:.0f} ms of silence (declared plant lost by {e.get('noticed_by', 'the loop')})"
                if noticed is not None else "nothing outside the frozen loop acts on it")
        return (f"| {t_kill:.1f} | {sig} {comp} | {seen} | the loop stops acting | {e['t_restart']:.1f} | "
                f"{rec:.2f} (commands back) |"), (noticed if noticed is not None else float("nan")), rec
    k_kill = int(round(t_kill * 1000.0 / ms))
    outs = est if comp == "observer" else cmd
    o = next(((a, b) for a, b in outs if ks[b - 1] > k_kill - 200 and ks[b - 1] - ks[a] > 100), None)
    if o is None:
        return f"| {t_kill:.1f} | {sig} {comp} | not seen | | | |", None, None
    a, b = o
    if comp == "observer":
        age = I(rows[a], "estimate_age")  # the newest estimate's age when the controller gave up on it
        before = sorted(I(r, "estimate_age") for r in rows[max(0, a - 1000):a] if not I(r, "command_late"))
        usual = before[len(before) // 2] if before else 0  # its age when fresh: 1 when it arrives after the command
        back = resumption(rows, b)
        rec = after_restart(back, e) if back is not None else float("nan")
        return (f"| {t_kill:.1f} | {sig} observer | {age * ms:.0f} ms after its last estimate ({age - usual} periods "
                f"without a new one) | Controller I | {e['t_restart']:.1f} | {rec:.2f} (compensation back) |"), \
            (age - usual) * ms, rec
    first_missing = next((k for k in range(a, b) if I(rows[k], "command_missing")), None)
    noticed = (ks[first_missing] - ks[a] + 1) * ms if first_missing is not None else float("nan")
    rec = after_restart(b, e) if b < len(rows) else float("nan")
    return (f"| {t_kill:.1f} | {sig} {comp} | {noticed:.0f} ms after its last command | zero force | "
            f"{e['t_restart']:.1f} | {rec:.2f} (commands back) |"), noticed, rec


def report(rows, events, rate_hz=1000.0, expected=0):
    """One line per event: the outage it caused, how fast it was noticed, how long recovery took.
    Works on recordings with lost samples (sample indices from the times, not row numbers)."""
    ms = 1000.0 / rate_hz
    ks = [int(round(F(r, "t") * rate_hz)) for r in rows]
    est, cmd = estimate_outages(rows), command_outages(rows)
    lines = ["| t [s] | event | noticed after | safe action | restarted at [s] | recovered after restart [s] |",
             "|---|---|---|---|---|---|"]
    detect, recover = {}, {}
    def after_restart(row, e):
        """Recovery time [s] from the restart to `row`: in wall time when the events carry stamps
        (the plant may have lost simulated time around the restart), else in simulated time."""
        if "stamp_restart_ns" in e:
            return (int(rows[row]["stamp_ns"]) - e["stamp_restart_ns"]) * 1e-9
        return F(rows[row], "t") - e["t_restart"]

    for e in events:
        if "stamp_kill_ns" in e:  # wall-clock stamps -> simulated times of the recording
            e = dict(e, t_kill=sim_time_at(rows, e["stamp_kill_ns"]), t_restart=sim_time_at(rows, e["stamp_restart_ns"]))
        line, noticed, rec = event_line(rows, ks, est, cmd, e, ms, after_restart)
        lines.append(line)
        if noticed is not None:
            detect.setdefault(e["component"], []).append(noticed)
            recover.setdefault(e["component"], []).append(rec)
    late = sum(1 for r in rows if I(r, "command_late"))
    in_outages = sum(b - a for a, b in cmd if b - a > 100)
    gaps = [(ks[i], ks[i + 1]) for i in range(len(ks) - 1) if ks[i + 1] - ks[i] != 1]
    worst = lambda xs: max((x for x in xs if x == x), default=float("nan"))  # NaN: not measured
    summary = {c: {"events": len(detect[c]), "noticed_max_ms": worst(detect[c]),
                   "recovered_max_s": worst(recover[c])} for c in detect}
    return lines, {"samples": len(rows), "expected": expected or len(rows),
                   "lost": sum(b - a - 1 for a, b in gaps), "gaps": len(gaps),
                   "late_commands": late, "late_outside_outages": late - in_outages, "summary": summary}


def main():
    global STALE, SETTLE, SAFE
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("action", choices=["check", "report"])
    ap.add_argument("csv")
    ap.add_argument("--samples", type=int, default=0, help="check: the number of samples the run must have")
    ap.add_argument("--rate", type=float, default=1000.0)
    ap.add_argument("--min-estimate-outages", type=int, default=0)
    ap.add_argument("--min-command-outages", type=int, default=0)
    ap.add_argument("--events", help="report: JSON list of {component, signal, t_kill, t_restart} or "
                                     "{component, signal, stamp_kill_ns, stamp_restart_ns} (CLOCK_MONOTONIC)")
    ap.add_argument("--stale", type=int, default=STALE, help="controller.estimate_stale_samples of the run")
    ap.add_argument("--settle", type=int, default=SETTLE, help="controller.settle_samples of the run")
    ap.add_argument("--safe", type=int, default=SAFE, help="plant.safe_state_periods of the run")
    a = ap.parse_args()
    STALE, SETTLE, SAFE = a.stale, a.settle, a.safe
    rows = load(a.csv)
    if a.action == "check":
        if a.samples:
            assert len(rows) == a.samples, f"{len(rows)} samples recorded, {a.samples} expected"
        ts = [F(r, "t") for r in rows]
        gaps = [(x, y) for x, y in zip(ts, ts[1:]) if abs(y - x - 1.0 / a.rate) > 1e-6]
        assert not gaps, f"the recording has gaps: {gaps[:5]}"
        check(rows, a.min_estimate_outages, a.min_command_outages)
    else:
        lines, totals = report(rows, json.load(open(a.events)), a.rate, a.samples)
        print("\n".join(lines))
        print()
        print(json.dumps(totals))


if __name__ == "__main__":
    try:
        main()
    except AssertionError as e:
        print(f"FAIL: {e}", file=sys.stderr)
        sys.exit(1)
