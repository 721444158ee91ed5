#!/usr/bin/env python3
"""tune-walker: tunes the numbers of a hand-written controller by a random
hill climb, each try scored on its replay by `gp-sim --gait` (the census's
measure), not by its fitness.

The template is a record whose tunable numbers are written @NAME:VALUE~STEP@:
VALUE is the start, STEP the deviation of a try's normal perturbation;
@NAME@ elsewhere is the same number again (one period for every
oscillator, say).  A try changes 1 to 4 of them; it is kept when it scores
higher:

    (steps / maxSteps)^2 * max(rear, 0) * min(1, 0.2 + 0.8 * min(steps_1, steps_2) / 3)
    + 5 if upright for every step

With --walks a line that walks by the census's rule (its walks column) earns 5
more.  With --tests the replay is `gp-sim --gait --tests` and a try's score is
the sum of that score over every test line (a character's pushed tests,
say); with --seeds A,B,... it is replayed once with each run seed (-s A,
-s B, ...: the seed draws the pushes' times) and the scores are summed.

The same template, config, count, seed and options give the same record
(Python's random.Random and a deterministic gp-sim).  Prints each
improvement to stderr and the best record to stdout.

usage: bench/tune-walker.py [--gp-sim PATH] [--tests] [--seeds A,B,...] [--walks]
                            TEMPLATE CFG TRIES SEED
"""
import os
import random
import re
import subprocess
import sys

NUMBER = re.compile(r"@([A-Za-z_][A-Za-z0-9_]*)(?::([-+0-9.eE]+)~([-+0-9.eE]+))?@")


def usage(msg=None):
    if msg:
        sys.stderr.write("tune-walker: %s\n" % msg)
    sys.stderr.write("usage: bench/tune-walker.py [--gp-sim PATH] [--tests] [--seeds A,B,...] [--walks]\n"
                     "                            TEMPLATE CFG TRIES SEED\n")
    sys.exit(2)


def main(argv):
    here = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    sim = os.path.join(here, "bin", "gp-sim")
    args = argv[1:]
    if args and args[0] in ("-h", "--help"):
        sys.stdout.write(__doc__)
        return 0
    tests, seeds, walks = False, [None], False
    while args and args[0].startswith("--"):
        if args[0] == "--gp-sim" and len(args) >= 2:
            sim, args = args[1], args[2:]
        elif args[0] == "--tests":
            tests, args = True, args[1:]
        elif args[0] == "--walks":
            walks, args = True, args[1:]
        elif args[0] == "--seeds" and len(args) >= 2:
            try:
                seeds = [int(x) for x in args[1].split(",")]
            except ValueError:
                usage("--seeds takes whole numbers separated by commas")
            args = args[2:]
        else:
            usage("unknown option %s" % args[0])
    if len(args) != 4:
        usage("expected TEMPLATE CFG TRIES SEED")
    template, cfg, tries, seed = args
    try:
        tries, seed = int(tries), int(seed)
    except ValueError:
        usage("TRIES and SEED are whole numbers")
    try:
        with open(template) as f:
            text = f.read().strip()
    except OSError as e:
        sys.stderr.write("tune-walker: %s: %s\n" % (template, e.strerror))
        return 1
    names, start, step, uses = [], [], [], []
    for m in NUMBER.finditer(text):
        name, value, dev = m.groups()
        if value is not None:
            if name in names:
                sys.stderr.write("tune-walker: %s: @%s:...@ given twice\n" % (template, name))
                return 1
            try:
                start.append(float(value))
                step.append(float(dev))
            except ValueError:
                sys.stderr.write("tune-walker: %s: @%s@: not a number\n" % (template, name))
                return 1
            names.append(name)
        elif name not in names:
            sys.stderr.write("tune-walker: %s: @%s@ before its @%s:VALUE~STEP@\n" % (template, name, name))
            return 1
        uses.append(names.index(name))
    if not names:
        sys.stderr.write("tune-walker: %s: no @NAME:VALUE~STEP@ number to tune\n" % template)
        return 1
    parts = NUMBER.split(text)[::4]

    def record(v):
        return "".join(p + (repr(v[uses[i]]) if i < len(uses) else "") for i, p in enumerate(parts))

    def line_score(col):
        steps = int(col["steps"]) / 1000.0
        each = min(int(col["steps_1"]), int(col["steps_2"]))
        f = steps * steps * max(float(col["rear"]), 0) * min(1, 0.2 + 0.8 * each / 3.0)
        f += 5 if col["upright"] == "yes" else 0
        return f + (5 if walks and col["walks"] == "yes" else 0)

    def score(v):
        total, shown = 0.0, []
        for s in seeds:
            cmd = [sim, "-c", cfg, "--gait"] + (["--tests"] if tests else [])
            cmd += ["-s", str(s)] if s is not None else []
            out = subprocess.run(cmd + ["-"], input=record(v) + "\n",
                                 capture_output=True, text=True)
            lines = out.stdout.splitlines()
            if out.returncode != 0 or len(lines) < 2:
                sys.stderr.write(out.stderr)
                raise SystemExit(1)
            head = lines[0].split()
            for line in lines[1:]:
                col = dict(zip(head, line.split()))
                total += line_score(col)
                shown.append(line)
        if not tests and seeds == [None]:
            return total, shown[0]
        ups = sum(1 for line in shown if dict(zip(head, line.split()))["upright"] == "yes")
        walks = sum(1 for line in shown if dict(zip(head, line.split()))["walks"] == "yes")
        return total, "%d/%d upright, %d walk" % (ups, len(shown), walks)

    rng = random.Random(seed)
    best = start
    best_f, best_line = score(best)
    sys.stderr.write("start %.3f %s\n" % (best_f, best_line))
    for i in range(tries):
        v = best[:]
        for j in rng.sample(range(len(v)), rng.randint(1, min(4, len(v)))):
            v[j] += rng.gauss(0, step[j])
        f, line = score(v)
        if f > best_f:
            best, best_f, best_line = v, f, line
            sys.stderr.write("try %d %.3f %s\n" % (i + 1, best_f, best_line))
    sys.stdout.write(record(best) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
