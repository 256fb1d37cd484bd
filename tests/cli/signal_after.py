#!/usr/bin/env python3
"""Runs a command, waits until its stderr shows TEXT (bounded), lets it run --after seconds, sends
it a signal and waits for it to exit (bounded). Exits with the command's exit code (its stdout
and stderr are saved to LOG.out / LOG.err), or 3 if TEXT never came or 4 if it did not exit
within --bound seconds after the signal (in both cases it is killed).

  signal_after.py --text 'running' --signal INT --bound 10 --log DIR/run -- aftc-sim --scenario ...
"""
import argparse
import signal
import subprocess
import sys
import threading
import time


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--text", required=True, help="stderr text that says the command has started")
    ap.add_argument("--signal", default="INT", choices=["INT", "TERM"])
    ap.add_argument("--start-timeout", type=float, default=60.0, help="seconds to wait for --text")
    ap.add_argument("--after", type=float, default=0.0,
                    help="seconds to let it run after --text before the signal (not needed for correctness)")
    ap.add_argument("--bound", type=float, default=10.0, help="seconds allowed between signal and exit")
    ap.add_argument("--log", required=True, help="path prefix for .out and .err")
    ap.add_argument("cmd", nargs=argparse.REMAINDER)
    a = ap.parse_args()
    cmd = a.cmd[1:] if a.cmd and a.cmd[0] == "--" else a.cmd
    if not cmd:
        ap.error("no command")

    out = open(a.log + ".out", "wb")
    p = subprocess.Popen(cmd, stdout=out, stderr=subprocess.PIPE)
    started = threading.Event()
    err_lines = []

    def read_stderr():
        for line in p.stderr:
            err_lines.append(line)
            if a.text.encode() in line:
                started.set()

    reader = threading.Thread(target=read_stderr, daemon=True)
    reader.start()

    def finish(code, why):
        if p.poll() is None:
            p.kill()
            p.wait()
        reader.join(timeout=5)
        with open(a.log + ".err", "wb") as f:
            f.writelines(err_lines)
        if why:
            print("signal_after: " + why, file=sys.stderr)
        sys.exit(code)

    deadline = time.monotonic() + a.start_timeout
    while not started.wait(timeout=0.05):
        if p.poll() is not None:
            finish(3, "command exited (rc %d) before printing %r" % (p.returncode, a.text))
        if time.monotonic() > deadline:
            finish(3, "no %r on stderr within %g s" % (a.text, a.start_timeout))
    time.sleep(a.after)
    sent = time.monotonic()
    p.send_signal(signal.SIGINT if a.signal == "INT" else signal.SIGTERM)
    try:
        rc = p.wait(timeout=a.bound)
    except subprocess.TimeoutExpired:
        finish(4, "still running %g s after SIG%s" % (a.bound, a.signal))
    print("signal_after: exit %d %.2f s after SIG%s" % (rc, time.monotonic() - sent, a.signal))
    finish(rc, "")


if __name__ == "__main__":
    main()
