"""Progress of evolution batches and runs, read from what the drivers write.

Everything here reads files that may be growing while an evolution runs,
so a missing file or a half-written last line is normal, never an error.
"""

import os

import gppipe

EVOLUTION = "evolution"
DATA_RUN = "data"


def read_text(path, limit=64 * 1024):
    try:
        with open(path, encoding="utf-8", errors="replace") as f:
            return f.read(limit)
    except OSError:
        return ""


def config_value(path, key):
    """The value of a "key value" line of a config file, or None."""
    for line in read_text(path, 1024 * 1024).splitlines():
        words = line.split("#", 1)[0].split()
        if len(words) >= 2 and words[0] == key:
            return words[1]
    return None


def characters(root):
    """(job, sequence, character) of every character that has evolutions."""
    return [(l[0], l[1], l[3]) for l in
            gppipe.match(root, ("+", "+", EVOLUTION, "+"), warn=None)]


def batches(root, job, sequence, character):
    return [l[4] for l in
            gppipe.match(root, (job, sequence, EVOLUTION, character, "+"), warn=None)]


def runs(root, batch_levels):
    return [name for name in gppipe.children(root, batch_levels, warn=None)
            if name != DATA_RUN]


def penalty_progress(path):
    """(highest generation, best fitness) from a penalty.txt, None where unknown."""
    generation = best = None
    try:
        f = open(path, encoding="utf-8", errors="replace")
    except OSError:
        return None, None
    width = None
    with f:
        for line in f:
            if not line.endswith("\n"):
                break           # the last line is still being written
            words = line.split()
            if len(words) < 6 or words[0] != "Penalty":
                continue
            if words[1] == "cycle":
                width = len(words)
                continue
            if width is not None and len(words) != width:
                continue
            try:
                gen, fitness = int(words[3]), float(words[-1])
            except ValueError:
                continue        # a line still being written
            generation = gen if generation is None else max(generation, gen)
            if fitness == fitness:      # NaN never counts as best
                best = fitness if best is None else max(best, fitness)
    return generation, best


def run_progress(run_dir):
    """(generations done, best fitness) of one run directory."""
    done = None
    try:
        names = os.listdir(gppipe.run_file(run_dir, "syntax"))
    except OSError:
        names = []
    for name in names:
        if gppipe.generation_of(name):
            done = max(done or 0, gppipe.generation_of(name))
    generation, best = penalty_progress(gppipe.run_file(run_dir, "penalty"))
    if done is None:
        done = generation
    return done, best


def total_generations(root, batch_levels, run=None):
    """The generations key of the batch's run.cfg (or of a run's own config)."""
    value = config_value(os.path.join(root, *batch_levels, DATA_RUN, "config", "text",
                                      "run.cfg"), "generations")
    if value is None and run:
        value = config_value(gppipe.run_file(os.path.join(root, *batch_levels, run),
                                             "config"), "generations")
    try:
        return int(value)
    except (TypeError, ValueError):
        return None


class Batch:
    """What the TUI shows about one batch."""

    def __init__(self, root, batch_levels):
        config = os.path.join(root, *batch_levels, DATA_RUN, "config", "text")
        self.levels = tuple(batch_levels)
        self.description = read_text(os.path.join(config, "description.txt")).strip()
        self.started = read_text(os.path.join(config, "started.txt")).strip()
        self.total = total_generations(root, batch_levels)
        self.runs = []
        for name in runs(root, batch_levels):
            done, best = run_progress(os.path.join(root, *batch_levels, name))
            total = self.total or total_generations(root, batch_levels, name)
            self.runs.append((name, done, total, best))


def format_progress(done, total, best):
    done_text = "-" if done is None else str(done)
    total_text = "?" if total is None else str(total)
    best_text = "-" if best is None else "%.6g" % best
    return "gen %s/%s  best %s" % (done_text, total_text, best_text)
