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


def table_progress(path):
    """(last generation, best fitness) from a table.txt, None where unknown."""
    text = read_text(path, 4 * 1024 * 1024)
    lines = text.splitlines()
    if not text.endswith("\n") and lines:
        lines.pop()             # the last line is still being written
    if not lines:
        return None, None
    header = lines[0].split("\t")
    if "Max.fitness" not in header:
        return None, None
    column = header.index("Max.fitness")
    generation = best = None
    for line in lines[1:]:
        fields = line.split("\t")
        try:
            gen = int(fields[0])
        except (ValueError, IndexError):
            continue
        generation = gen if generation is None else max(generation, gen)
        try:
            fitness = float(fields[column])
        except (ValueError, IndexError):
            continue
        if fitness == fitness:
            best = fitness if best is None else max(best, fitness)
    return generation, best


def is_complete(run_dir):
    """True when the run ended early, at its stopFitness (raw/text/complete.txt)."""
    return os.path.isfile(gppipe.run_file(run_dir, "complete"))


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
    # The table is small and rewritten every generation; penalty.txt is
    # read only for runs without one.
    generation, best = table_progress(gppipe.run_file(run_dir, "table"))
    if generation is None:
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
        self.complete = set()
        started = runs(root, batch_levels)
        for name in started:
            done, best = run_progress(os.path.join(root, *batch_levels, name))
            total = self.total or total_generations(root, batch_levels, name)
            self.runs.append((name, done, total, best))
            if is_complete(os.path.join(root, *batch_levels, name)):
                self.complete.add(name)
        # The runs planned: one seed a line in seeds.txt, run-001 onwards.
        seeds = [l for l in read_text(os.path.join(config, "seeds.txt")).splitlines() if l.strip()]
        self.planned = max(len(seeds), len(started))
        self.waiting = [name for name in ("run-%03d" % k for k in range(1, len(seeds) + 1))
                        if name not in started]


def format_progress(done, total, best):
    done_text = "-" if done is None else str(done)
    total_text = "?" if total is None else str(total)
    best_text = "-" if best is None else "%.6g" % best
    return "gen %s/%s  best %s" % (done_text, total_text, best_text)
