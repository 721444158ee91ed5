#!/usr/bin/python3
"""jobs.py ROUNDS COMMAND [ARG ...]: runs COMMAND with -j 1 and with -j 2 in
turns, ROUNDS times, and prints the speed-up of -j 2 (the median of the
rounds' ratios of wall time) beside the CPU time each took, from the
kernel's accounting (getrusage).  Both must write the same bytes.

The CPU line helps read a speed-up below 2: when -j 2 spends about the
CPU time of -j 1, the work divided evenly and the second core was missing
part of the time (taken by the host's other guests); when it spends
more, each thread ran slower (threads costing each other caches or memory,
or two virtual cores sharing one physical core)."""
import resource
import statistics
import subprocess
import sys
import time


def timed(command):
    """Wall and CPU seconds of one run, and what it wrote."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.monotonic()
    run = subprocess.run(command, stdout=subprocess.PIPE)
    wall = time.monotonic() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if run.returncode:
        sys.exit("jobs.py: %s exited with status %d" % (command[0], run.returncode))
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return wall, cpu, run.stdout


def main():
    if len(sys.argv) < 3:
        sys.exit("usage: jobs.py ROUNDS COMMAND [ARG ...]")
    rounds, command = int(sys.argv[1]), sys.argv[2:]
    with open("/proc/loadavg") as f:
        load = f.read().split()[0]
    walls = {1: [], 2: []}
    cpus = {1: [], 2: []}
    for _ in range(rounds):
        out = {}
        for jobs in (1, 2):
            wall, cpu, out[jobs] = timed(command + ["-j", str(jobs)])
            walls[jobs].append(wall)
            cpus[jobs].append(cpu)
        if out[1] != out[2]:
            print("sim.jobs2_speedup not made: -j 2 wrote other bytes than -j 1")
            sys.exit(1)
    ratios = sorted(a / b for a, b in zip(walls[1], walls[2]))
    cpu_ratio = statistics.median(b / a for a, b in zip(cpus[1], cpus[2]))
    fmt = lambda xs: " ".join("%.3f" % x for x in xs)
    print("sim.jobs1_seconds %s" % fmt(walls[1]))
    print("sim.jobs2_seconds %s" % fmt(walls[2]))
    print("sim.jobs2_cpu_over_jobs1 %.3f (CPU time of -j 2 over -j 1, median of %d rounds)" % (cpu_ratio, rounds))
    print("sim.jobs2_speedup %.2f (median of %d rounds, %.2f to %.2f, load average %s at the start; aim >= 1.9; "
          "same bytes: yes)" % (statistics.median(ratios), rounds, ratios[0], ratios[-1], load))


main()
