#!/usr/bin/env python3
"""Where a one-node Slurm cluster's time went in an aftc campaign, from its slurmctld.log.

    python3 bench/slurm_schedule.py SLURMCTLD_LOG CPUS

Reads the submission, start and end of the first array job's tasks and of the merge job (the next
job) and prints: the span from submission to the merge's end, the cores' time in tasks, the cores'
idle time before the last task ended (the first start's wait, the gaps between tasks, the tail
where fewer tasks than cores were left), and the merge's wait and duration. Independent of how
fast the tasks ran, so a loaded machine changes these figures far less than it changes wall times.
Exit 2 when the log lacks the lines.
"""
import datetime
import re
import sys


def seconds(stamp):
    return datetime.datetime.fromisoformat(stamp).timestamp()


def main():
    if len(sys.argv) != 3:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    cpus = int(sys.argv[2])
    submit, start, end = {}, {}, {}
    line_re = re.compile(r"^\[([^\]]+)\] (.*?)JobId=(\d+(?:_\d+)?)")
    with open(sys.argv[1]) as log:
        for line in log:
            m = line_re.match(line)
            if not m:
                continue
            t, what, job = seconds(m.group(1)), m.group(2), m.group(3)
            if "submit_batch_job" in what:
                submit.setdefault(job, t)
            elif "Allocate" in what or "Started" in what:
                start.setdefault(job, t)
            elif "_job_complete" in what and line.rstrip().endswith("done"):
                end[job] = t
    jobs = sorted(submit, key=lambda j: submit[j])
    if len(jobs) < 2:
        print("slurm_schedule.py: no array and merge job in the log", file=sys.stderr)
        return 2
    array, merge = jobs[0], jobs[1]
    tasks = [j for j in start if j.startswith(array + "_")]
    if not tasks or merge not in start or merge not in end or any(t not in end for t in tasks):
        print("slurm_schedule.py: the campaign's jobs did not all start and end in the log", file=sys.stderr)
        return 2
    t0 = submit[array]
    first = min(start[t] for t in tasks)
    last = max(end[t] for t in tasks)
    busy = sum(end[t] - start[t] for t in tasks)
    idle = cpus * (last - t0) - busy
    span = end[merge] - t0
    print(f"{len(tasks)} tasks on {cpus} CPUs: submission to merged {span:.1f} s; tasks {busy:.1f} core-s; "
          f"cores idle before the last task ended {idle:.1f} core-s ({100 * idle / (cpus * (last - t0)):.2f} %), "
          f"of which {cpus * (first - t0):.1f} before the first start; merge waited {start[merge] - last:.2f} s "
          f"and took {end[merge] - start[merge]:.2f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
