"""aftc-sim on a scenario written from a dict: the cases of its report.json, by name.

Used by the benchmark scripts of bench/ that build their scenarios in code.
"""
import json
import os
import platform
import subprocess

import yaml


def run_cases(sim, scenario, gains, work):
    """Writes SCENARIO (a dict) into WORK, runs SIM on it with GAINS and returns
    ({case name: report case}, run directory). Raises CalledProcessError if aftc-sim fails."""
    path = os.path.join(work, scenario["name"] + ".yaml")
    with open(path, "w") as f:
        yaml.safe_dump(scenario, f, sort_keys=False)
    out_dir = os.path.join(work, "run")
    out = subprocess.run([sim, "--scenario", path, "--gains", gains, "--out", out_dir, "--json"],
                         check=True, capture_output=True, text=True).stdout
    return {c["name"]: c for c in json.loads(out)["cases"]}, out_dir


def machine():
    """The machine a table was measured on: "2 cores, x86_64, Linux 6.1.0"."""
    return "%d cores, %s, %s %s" % (os.cpu_count(), platform.machine(), platform.system(), platform.release())


def bench_arguments(doc, section, extra=None):
    """The arguments of a benchmark script: --sim, --design, --results (the markdown file whose
    section SECTION gets the table); `extra(parser)` adds the script's own."""
    import argparse
    p = argparse.ArgumentParser(description=doc, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--sim", required=True)
    p.add_argument("--design", required=True)
    if extra:
        extra(p)
    p.add_argument("--results", help="write the table into this markdown file's section " + section)
    return p.parse_args()


def publish(text, results, section, script):
    """Prints the table, and writes it into the section SECTION of RESULTS when given."""
    from write_section import write_section
    if results:
        write_section(results, section, script, text)
    print(text, end="")
