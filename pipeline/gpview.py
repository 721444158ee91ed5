"""gp-view: a local web application over the data root.

Browse characters, batches, runs and generations by address; watch one
individual's motion in 3-D; compare nine side by side; mark individuals
and write them back as a samples file for gp-evolve --samples.

A motion is re-simulated by gp-sim --trace (the code that scored it) and
kept, as JSON, in the run's visualisation category:

    Job:Sequence:visualisation:Character.Batch:Run:motion:json/FILE-ID.json

The server writes nothing else but the samples files that "export as
samples" asks for (Job:Sequence:evolution:Character.Batch:data:samples:text/
samples-NNN.sx, never overwriting one).  Every path it reads or writes is
confined to the data root; the browser's files come from share/view and
Debian's libjs-three.
"""

import hashlib
import html
import http.server
import json
import os
import re
import socketserver
import subprocess
import sys
import tempfile
import threading
import urllib.parse

import gpcli
import gpfile
import gppipe
import gprun

DESCRIPTION = """\
Serve the data root to a web browser: browse batches, runs and generations,
watch one individual's motion in 3-D, compare nine side by side and export
the ones marked as a samples file.  ADDRESS (a character, batch or run)
opens that place.  With --export, write one self-contained HTML page that
plays the individuals named (run addresses, RUN@GEN for the best of a
generation, RUN@GEN#ID or RUN@best#ID for one individual) without a server.
See gp-view(1)."""

HERE = os.path.dirname(os.path.abspath(__file__))
THREE_DIR = "/usr/share/javascript/three"
# The files of libjs-three the pages use, by the name they are served as.
THREE_FILES = {"three.min.js": "three.min.js",
               "OrbitControls.js": "examples/js/controls/OrbitControls.js",
               "GLTFLoader.js": "examples/js/loaders/GLTFLoader.js"}
VISUALISATION = "visualisation"
EVOLUTION = "evolution"
RUN_LEVELS = 6
FILE_RE = re.compile(r"(gen-(\d+)|best|final)\.sx\Z")
ID_RE = re.compile(r"[A-Za-z0-9_.-]{1,80}\Z")
MAX_BODY = 1 << 20
MAX_PICKS = 1000
DIGITS = 5                # decimals kept of a position or quaternion
MOTION_FORMAT = "2"       # of the cached JSON: 2 has the terms and sets over time


def first_existing(*candidates):
    for c in candidates:
        if os.path.exists(c):
            return os.path.normpath(c)
    return os.path.normpath(candidates[0])


# The source tree keeps share/view and bin beside pipeline/; an installed
# copy has them in share/gp/view and bin (pipeline is share/gp/pipeline).
SHARE_VIEW = first_existing(os.path.join(HERE, "..", "share", "view"),
                            os.path.join(HERE, "..", "view"))
BIN_DIR = first_existing(os.path.join(HERE, "..", "bin", "gp-sim"),
                         os.path.join(HERE, "..", "..", "..", "bin", "gp-sim"))
BIN_DIR = os.path.dirname(BIN_DIR)


class ViewError(Exception):
    """A request that cannot be answered; status is the HTTP status."""

    def __init__(self, status, message):
        super().__init__(message)
        self.status = status




def inside_root(root, path):
    """The real path of `path`, which must lie inside the data root (403)."""
    try:
        return gppipe.confine(root, path)
    except gppipe.AddressError as e:
        raise ViewError(403, str(e))


def parse_address(text, patterns=False):
    try:
        return gppipe.parse(text, patterns)
    except gppipe.AddressError as e:
        raise ViewError(400, str(e))


def read_text(root, path, limit=64 * 1024 * 1024):
    real = inside_root(root, path)
    try:
        with open(real, encoding="utf-8", errors="replace") as f:
            return f.read(limit)
    except OSError as e:
        raise ViewError(404, "%s: %s" % (os.path.relpath(path, root), e.strerror))


# Records ---------------------------------------------------------------

_FIELD = {name: re.compile(r"\(%s ([^()\s]+)\)" % name) for name in ("id", "gen", "fitness", "op")}
_TERMS = re.compile(r"\(terms((?:\s*\([^()\s]+ [^()\s]+\))*)\s*\)")
_TERM = re.compile(r"\(([^()\s]+) ([^()\s]+)\)")


def number(text):
    try:
        return float(text)
    except (TypeError, ValueError):
        return float("nan")


def record_info(line):
    """The fields of one record line that the pages show."""
    info = {"line": line}
    for name, regex in _FIELD.items():
        m = regex.search(line)
        info[name] = m.group(1) if m else None
    m = _TERMS.search(line)
    info["terms"] = _TERM.findall(m.group(1)) if m else []
    return info


def read_records(root, path):
    """The records of a generation file, best first (a stable sort by fitness)."""
    records = [record_info(line) for line in read_text(root, path).splitlines()
               if line.startswith("(ind")]

    def key(r):
        f = number(r["fitness"])
        return (0, -f) if f == f else (1, 0)
    records.sort(key=key)
    for rank, r in enumerate(records, 1):
        r["rank"] = rank
    return records


def format_fitness(text):
    f = number(text)
    return "-" if text is None else ("%.6g" % f if f == f else text)


# Runs and picks --------------------------------------------------------

def run_levels(text):
    levels = parse_address(text)
    if len(levels) != RUN_LEVELS:
        raise ViewError(400, 'address "%s" names a %s, not a run '
                        '(Job:Sequence:Category:Character.Batch:Run)'
                        % (text, gppipe.LEVELS[len(levels) - 1]))
    if levels[5] == gprun.DATA_RUN:
        raise ViewError(400, 'address "%s" is the data run of a batch, not a run' % text)
    return levels


def run_path(root, levels):
    path = gppipe.to_path(root, levels)
    real = inside_root(root, path)
    if not os.path.isdir(real):
        raise ViewError(404, "no run %s in the data root" % gppipe.format_address(levels))
    return path


def generation_files(root, levels):
    """The record files of a run: best.sx first, then gen-NNN.sx by number."""
    folder = gppipe.run_file(run_path(root, levels), "syntax")
    try:
        inside_root(root, folder)
        names = os.listdir(folder)
    except (OSError, ViewError):
        return []
    gens = sorted((int(m.group(2)), n) for n in names
                  for m in [FILE_RE.match(n)] if m and m.group(2))
    return (["best.sx"] if "best.sx" in names else []) + [n for _, n in gens]


def default_file(root, levels):
    files = generation_files(root, levels)
    if not files:
        raise ViewError(404, "run %s has no generation files yet" % gppipe.format_address(levels))
    return "best.sx" if "best.sx" in files else files[-1]


def check_file(name):
    if not FILE_RE.match(name or ""):
        raise ViewError(400, 'file "%s" is not a generation file (gen-NNN.sx, best.sx '
                        'or final.sx)' % name)
    return name


def records_of(root, levels, name):
    return read_records(root, os.path.join(gppipe.run_file(run_path(root, levels), "syntax"),
                                           check_file(name)))


def find_record(root, levels, name, ident=None, rank=None):
    records = records_of(root, levels, name)
    if not records:
        raise ViewError(404, "%s %s has no records" % (gppipe.format_address(levels), name))
    if ident:
        if not ID_RE.match(ident):
            raise ViewError(400, 'id "%s" is not an individual\'s id' % ident)
        for r in records:
            if r["id"] == ident:
                return r
        raise ViewError(404, "no individual %s in %s %s" % (ident, gppipe.format_address(levels), name))
    rank = rank or 1
    if not 1 <= rank <= len(records):
        raise ViewError(404, "%s %s has %d records, no rank %d"
                        % (gppipe.format_address(levels), name, len(records), rank))
    return records[rank - 1]


def file_generation(name, record):
    m = FILE_RE.match(name)
    if m and m.group(2):
        return int(m.group(2))
    try:
        return max(1, int(record.get("gen") or 1))
    except ValueError:
        return 1


def parse_pick(text):
    """RUN, RUN@GEN, RUN@GEN#ID, RUN@best#ID -> (run levels, file or None, id or None)."""
    ident = None
    if "#" in text:
        text, ident = text.split("#", 1)
    name = None
    if "@" in text:
        text, gen = text.split("@", 1)
        if gen in ("best", "final"):
            name = gen + ".sx"
        elif gen.isdigit():
            name = "gen-%03d.sx" % int(gen)
        else:
            raise ViewError(400, 'after "@" comes a generation number or "best", not "%s"' % gen)
    return run_levels(text), name, ident


# Motions ---------------------------------------------------------------

_cache_locks = {}
_cache_locks_guard = threading.Lock()


def cache_lock(key):
    with _cache_locks_guard:
        return _cache_locks.setdefault(key, threading.Lock())


def make_confined_dirs(root, levels):
    """Create the directory of an address level by level, inside the root."""
    path = root
    for name in levels:
        path = os.path.join(path, name)
        if not os.path.lexists(path):
            try:
                os.mkdir(path)
            except FileExistsError:
                pass
        inside_root(root, path)
        if not os.path.isdir(path):
            raise ViewError(409, "%s exists and is not a directory" % os.path.relpath(path, root))
    return path


_GROUP = re.compile(r"\(([^()\s]+)((?:\s+[^()\s]+)*)\s*\)")


def round_number(text):
    v = float(text)
    if v != v or v in (float("inf"), float("-inf")):
        return 0.0
    r = round(v, DIGITS)
    return 0.0 if r == 0 else r


def trace_to_motion(text):
    """The JSON form of a gp-sim trace: shapes, then per test the poses, the
    driving controller set, the blend weight and the fitness terms step by step."""
    lines = text.splitlines()
    if not lines or not lines[0].startswith("(trace"):
        raise ViewError(500, "gp-sim wrote no trace")
    header = lines[0]
    fields = {k: v.strip() for k, v in _GROUP.findall(header)}
    bodies = header[header.index("(bodies"):]
    shapes = []
    for name, rest in _GROUP.findall(bodies[len("(bodies"):]):
        words = rest.split()
        shapes.append({"name": name, "kind": words[0], "size": [float(w) for w in words[1:]]})
    names = [s["name"] for s in shapes]
    head = header[:header.index("(bodies")]
    head_groups = dict((k, v.split()) for k, v in _GROUP.findall(head))
    term_names = head_groups.get("terms", [])
    tests = {}
    for line in lines[1:]:
        if not line.startswith("(frame"):
            continue
        step = int(line.split()[1])
        groups = dict((k, v.split()) for k, v in _GROUP.findall(line))
        test = int(groups.get("test", ["0"])[0])
        t = tests.setdefault(test, {"steps": [], "driver": [], "blend": [], "poses": [],
                                    "terms": [[] for _ in term_names]})
        t["steps"].append(step)
        t["driver"].append(int(groups.get("driver", ["0"])[0]))
        t["blend"].append(round_number(groups.get("blend", ["0"])[0]))
        values = groups.get("terms", [])
        for i in range(len(term_names)):
            t["terms"][i].append(round_number(values[i]) if i < len(values) else 0.0)
        for n in names:
            t["poses"] += [round_number(w) for w in groups.get(n, ["0"] * 7)]
    phi = head_groups.get("phi", ["0"])[0]
    # In water: the surface's height, or None when the water fills the world.
    water = "water" in fields
    surface = fields.get("water", "infinite")
    surface = None if not water or surface == "infinite" else round_number(surface)
    return {"character": fields.get("character", ""), "dt": float(fields.get("dt", "0.01")),
            "water": water, "surface": surface,
            "main": fields.get("main", names[0] if names else ""), "shapes": shapes,
            "term_names": term_names, "phi": round_number(phi), "sets": head_groups.get("sets", []),
            "tests": [tests[k] for k in sorted(tests)]}


def tool(name):
    return os.path.join(BIN_DIR, name)


def resimulate(root, levels, name, record):
    """Run gp-sim --trace on one record with its run's config and seed."""
    run = run_path(root, levels)
    config = gppipe.run_file(run, "config")
    if not os.path.isfile(inside_root(root, config)):
        raise ViewError(404, "run %s has no raw:text config.cfg to replay with"
                        % gppipe.format_address(levels))
    seed_file = gppipe.run_file(run, "seed")
    seed = None
    if os.path.isfile(inside_root(root, seed_file)):
        words = read_text(root, seed_file, 4096).split()
        seed = words[0] if words else None
    gen = file_generation(name, record)
    command = [tool("gp-sim"), "-c", inside_root(root, config), "-g", str(gen)]
    if seed:
        command += ["-s", seed]
    # The batch's copy of the character, when there is one, so a moved data
    # root still replays.
    for copy in (gppipe.run_file(run, "character"),
                 os.path.join(os.path.dirname(run), gprun.DATA_RUN, "config", "text", "character.sx")):
        if os.path.isfile(copy):
            command.append("--character=" + inside_root(root, copy))
            break
    return command, gen, seed


def motion_address(levels, name, ident):
    vis = levels[:2] + (VISUALISATION,) + levels[3:6] + ("motion", "json")
    return vis, "%s-%s.json" % (name[:-3], ident)


def motion(root, levels, name, ident=None, rank=None):
    """The motion of one individual (re-simulated, or from the cache)."""
    record = find_record(root, levels, name, ident, rank)
    if not record["id"] or not ID_RE.match(record["id"]):
        raise ViewError(422, "a record of %s %s has no usable id" % (gppipe.format_address(levels), name))
    command, gen, seed = resimulate(root, levels, name, record)
    key_text = "\n".join([MOTION_FORMAT, record["line"], read_text(root, command[2]), str(seed), str(gen)]
                         + command[5:])
    key = hashlib.sha256(key_text.encode("utf-8")).hexdigest()
    vis, file_name = motion_address(levels, name, record["id"])
    with cache_lock((vis, file_name)):
        folder = os.path.join(root, *vis)
        cached = os.path.join(folder, file_name)
        if os.path.isfile(cached):
            try:
                data = json.loads(read_text(root, cached))
                if data.get("key") == key:
                    data["cached"] = True
                    return data
            except ValueError:
                pass
        folder = make_confined_dirs(root, vis)
        fd, trace_file = tempfile.mkstemp(prefix=".trace-", dir=folder)
        os.close(fd)
        try:
            result = subprocess.run(command + ["--trace", trace_file], input=record["line"] + "\n",
                                    stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                    universal_newlines=True)
            if result.returncode != 0:
                lines = result.stderr.strip().splitlines()
                raise ViewError(500, "gp-sim could not replay %s: %s"
                                % (record["id"], lines[-1] if lines else "exit %d" % result.returncode))
            with open(trace_file, encoding="utf-8") as f:
                data = trace_to_motion(f.read())
        finally:
            os.unlink(trace_file)
        replayed = record_info(result.stdout.strip().splitlines()[0] if result.stdout.strip() else "")
        data.update({
            "key": key, "id": record["id"], "run": gppipe.format_address(levels), "file": name,
            "generation": gen, "seed": seed, "rank": record["rank"], "op": record["op"],
            "recorded": {"fitness": record["fitness"], "terms": record["terms"]},
            "replayed": {"fitness": replayed["fitness"], "terms": replayed["terms"]},
            "address": gppipe.format_address(vis), "cache": file_name,
        })
        data["match"] = record["fitness"] is None or record["fitness"] == replayed["fitness"]
        def write(tmp):
            with open(tmp, "w", encoding="utf-8") as f:
                json.dump(data, f, separators=(",", ":"))
        gpfile.replace(os.path.join(folder, file_name), write)
        data["cached"] = False
        return data


# Samples export --------------------------------------------------------

def export_samples(root, picks):
    """Write the picked records as one new samples file; returns its address and path."""
    if not isinstance(picks, list) or not picks:
        raise ViewError(400, "nothing is marked: mark individuals before exporting")
    if len(picks) > MAX_PICKS:
        raise ViewError(400, "at most %d individuals in one samples file" % MAX_PICKS)
    lines, seen, characters = [], set(), set()
    first = None
    for pick in picks:
        if not isinstance(pick, dict):
            raise ViewError(400, "a pick is {run, file, id}")
        levels = run_levels(str(pick.get("run", "")))
        name = check_file(str(pick.get("file", "")))
        record = find_record(root, levels, name, str(pick.get("id", "")) or None)
        first = first or levels
        characters.add(levels[3])
        if (levels, record["id"]) not in seen:
            seen.add((levels, record["id"]))
            lines.append(record["line"])
    if len(characters) > 1:
        raise ViewError(400, "the marked individuals are of characters %s: a samples file "
                        "seeds one character" % ", ".join(sorted(characters)))
    target = first[:2] + (EVOLUTION,) + first[3:5] + (gprun.DATA_RUN, "samples", "text")
    folder = make_confined_dirs(root, target)
    text = "".join(line + "\n" for line in lines)
    for number_ in range(1, 10000):
        file_name = "samples-%03d.sx" % number_
        path = os.path.join(folder, file_name)
        try:
            fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o644)
        except FileExistsError:
            continue
        with os.fdopen(fd, "w", encoding="utf-8") as f:
            f.write(text)
        return {"address": gppipe.format_address(target), "file": file_name,
                "path": path, "count": len(lines)}
    raise ViewError(409, "%s already holds 9999 samples files" % gppipe.format_address(target))


# Listings --------------------------------------------------------------

def batch_info(root, levels):
    b = gprun.Batch(root, levels)
    best = [r[3] for r in b.runs if r[3] is not None]
    done = [r[1] for r in b.runs if r[1] is not None]
    return {"address": gppipe.format_address(levels), "name": levels[4],
            "description": b.description, "started": b.started, "runs": len(b.runs),
            "generations": "%s/%s" % (max(done) if done else "-", b.total or "?"),
            "best": max(best) if best else None,
            "run_list": [{"name": r[0], "done": r[1], "total": r[2], "best": r[3]} for r in b.runs]}


def all_batches(root):
    found = []
    for job, sequence, character in gprun.characters(root):
        for b in gprun.batches(root, job, sequence, character):
            found.append(gppipe.format_address((job, sequence, EVOLUTION, character, b)))
    return found


def batch_choices(root, batch_text):
    """What the review page's drop-downs offer for one batch: runs, their
    generation files and the number of records in each."""
    levels = parse_address(batch_text)
    if len(levels) != 5:
        raise ViewError(400, 'address "%s" is not a batch (Job:Sequence:Category:Character.Batch)'
                        % batch_text)
    inside_root(root, gppipe.to_path(root, levels))
    runs = {}
    for run in gprun.runs(root, levels):
        rl = levels + (run,)
        files = generation_files(root, rl)
        runs[run] = [{"file": f, "count": count_records(root, rl, f)} for f in files]
    return {"batch": batch_text, "runs": runs}


def count_records(root, levels, name):
    path = os.path.join(gppipe.run_file(os.path.join(root, *levels), "syntax"), name)
    try:
        with open(inside_root(root, path), "rb") as f:
            return sum(1 for line in f if line.startswith(b"(ind"))
    except OSError:
        return 0


def best_of_batch(root, batch_levels, count=9):
    """The `count` best individuals of a batch, over its runs' best or last generations."""
    pool = []
    for run in gprun.runs(root, batch_levels):
        rl = batch_levels + (run,)
        # The best ever (best.sx) and the ranked last generation, each id once.
        files = generation_files(root, rl)
        seen = set()
        for name in [f for f in files if f == "best.sx"] + [f for f in files if f != "best.sx"][-1:]:
            try:
                records = records_of(root, rl, name)
            except ViewError:
                continue
            for r in records[:count]:
                if r["id"] in seen:
                    continue
                seen.add(r["id"])
                f = number(r["fitness"])
                pool.append((f if f == f else float("-inf"), gppipe.format_address(rl), name, r["id"]))
    pool.sort(key=lambda p: -p[0])
    return [{"run": p[1], "file": p[2], "id": p[3]} for p in pool[:count]]


# Pages -----------------------------------------------------------------

def esc(text):
    return html.escape(str(text), quote=True)


def link(path, **query):
    return esc(path + ("?" + urllib.parse.urlencode(query) if query else ""))


def page(title, body, scripts=(), data=None):
    head = ['<!DOCTYPE html><html><head><meta charset="utf-8"><title>%s</title>' % esc(title),
            '<link rel="stylesheet" href="/static/view.css"></head><body>',
            '<header><a href="/">gp-view</a> %s</header>' % esc(title)]
    tail = []
    if data is not None:
        tail.append('<script id="gp-data" type="application/json">%s</script>' % json_for_html(data))
    for s in scripts:
        tail.append('<script src="%s"></script>' % esc(s))
    return "".join(head) + body + "".join(tail) + "</body></html>"


def json_for_html(data):
    return json.dumps(data, separators=(",", ":")).replace("</", "<\\/").replace("<!--", "<\\!--")


def error_page(status, message):
    body = ('<main class="error"><h1>%d %s</h1><p id="reason">%s</p><p><a href="/">back to the '
            'data root</a></p></main>' % (status, esc(http.server.BaseHTTPRequestHandler.responses
                                                     .get(status, ("Error",))[0]), esc(message)))
    return page("error", body)


def table(headers, rows):
    out = ["<table><tr>%s</tr>" % "".join("<th>%s</th>" % esc(h) for h in headers)]
    for row in rows:
        out.append("<tr>%s</tr>" % "".join("<td>%s</td>" % cell for cell in row))
    return "".join(out) + "</table>"


def browse_page(root, query):
    text = query.get("addr", "")
    if not text:
        rows = []
        for job, sequence, character in gprun.characters(root):
            address = gppipe.format_address((job, sequence, EVOLUTION, character))
            count = len(gprun.batches(root, job, sequence, character))
            rows.append(['<a href="%s">%s</a>' % (link("/browse", addr=address), esc(address)), str(count)])
        body = "<main><h1>characters</h1>%s%s</main>" % (
            table(["character", "batches"], rows),
            "" if rows else "<p>no evolutions yet: nothing matches +:+:evolution:+</p>")
        return page("data root " + root, body)
    levels = parse_address(text)
    path = gppipe.to_path(root, levels)
    inside_root(root, path)
    if not os.path.isdir(path):
        raise ViewError(404, "nothing at %s in the data root" % text)
    if len(levels) == 4:
        rows = []
        for b in gprun.batches(root, *levels[:2], levels[3]):
            info = batch_info(root, levels + (b,))
            rows.append(['<a href="%s">%s</a>' % (link("/browse", addr=info["address"]), esc(b)),
                         esc(info["description"]), esc(info["started"]), str(info["runs"]),
                         esc(info["generations"]), esc(format_fitness(info["best"]) if info["best"] is not None else "-"),
                         '<a href="%s">review</a>' % link("/review", batch=info["address"])])
        body = "<main><h1>batches of %s</h1>%s</main>" % (esc(text), table(
            ["batch", "description", "started", "runs", "generations", "best", ""], rows))
        return page(text, body)
    if len(levels) == 5:
        info = batch_info(root, levels)
        rows = []
        for r in info["run_list"]:
            address = gppipe.format_address(levels + (r["name"],))
            rows.append(['<a href="%s">%s</a>' % (link("/browse", addr=address), esc(r["name"])),
                         "%s/%s" % (r["done"] if r["done"] is not None else "-", r["total"] or "?"),
                         esc("%.6g" % r["best"] if r["best"] is not None else "-"),
                         '<a href="%s">view best</a>' % link("/view", run=address)])
        body = ('<main><h1>batch %s</h1><p class="desc">%s</p><p>started %s &middot; '
                '<a href="%s">review the nine best</a></p>%s</main>'
                % (esc(text), esc(info["description"]), esc(info["started"]),
                   link("/review", batch=text), table(["run", "generations", "best", ""], rows)))
        return page(text, body)
    if len(levels) == 6 and levels[5] != gprun.DATA_RUN:
        name = query.get("file")
        if name:
            records = records_of(root, levels, name)
            rows = [[str(r["rank"]), '<a href="%s">%s</a>' % (link("/view", run=text, file=name, id=r["id"]), esc(r["id"])),
                     esc(format_fitness(r["fitness"])), esc(r["op"] or ""),
                     esc(" ".join("%s %s" % t for t in r["terms"]))] for r in records]
            body = "<main><h1>%s %s</h1>%s</main>" % (esc(text), esc(name), table(
                ["rank", "id", "fitness", "op", "terms"], rows))
            return page(text + " " + name, body)
        rows = []
        for f in generation_files(root, levels):
            records = records_of(root, levels, f)
            best = records[0] if records else {"id": "-", "fitness": None}
            rows.append(['<a href="%s">%s</a>' % (link("/browse", addr=text, file=f), esc(f)),
                         str(len(records)), esc(best["id"]), esc(format_fitness(best["fitness"])),
                         '<a href="%s">view best</a>' % link("/view", run=text, file=f)])
        body = "<main><h1>run %s</h1>%s</main>" % (esc(text), table(
            ["generation", "individuals", "best", "fitness", ""], rows))
        return page(text, body)
    rows = ['<a href="%s">%s</a>' % (link("/browse", addr=gppipe.format_address(levels + (c,))), esc(c))
            for c in gppipe.children(root, levels, warn=None)]
    body = "<main><h1>%s</h1><ul>%s</ul></main>" % (esc(text), "".join("<li>%s</li>" % r for r in rows))
    return page(text, body)


def viewer_page(root, query):
    levels = run_levels(query.get("run", ""))
    name = query.get("file") or default_file(root, levels)
    rank = query.get("rank")
    rank = int(rank) if rank and rank.isdigit() else None
    record = find_record(root, levels, name, query.get("id") or None, rank)
    pick = {"run": gppipe.format_address(levels), "file": name, "id": record["id"]}
    body = ('<main id="viewer" class="viewer"><div id="stage"></div><div id="panel"></div></main>')
    return page("%s %s %s" % (pick["run"], name, record["id"]), body,
                ["/three/three.min.js", "/three/OrbitControls.js", "/static/view.js"],
                {"mode": "viewer", "picks": [pick], "options": viewer_options(query)})


def viewer_options(query):
    options = {}
    for key in ("t", "paused", "speed", "ghosts", "test"):
        if key in query:
            options[key] = query[key]
    return options


def review_page(root, query):
    batch = query.get("batch") or ""
    if not batch:
        batches = all_batches(root)
        if not batches:
            raise ViewError(404, "no batches in the data root to review")
        batch = batches[-1]
    levels = parse_address(batch)
    if len(levels) != 5:
        raise ViewError(400, 'address "%s" is not a batch (Job:Sequence:Category:Character.Batch)' % batch)
    path = gppipe.to_path(root, levels)
    inside_root(root, path)
    if not os.path.isdir(path):
        raise ViewError(404, "no batch %s in the data root" % batch)
    picks = best_of_batch(root, levels)
    data = {"mode": "review", "batch": batch, "picks": picks, "batches": all_batches(root),
            "choices": {batch: batch_choices(root, batch)}, "options": viewer_options(query)}
    body = '<main id="review" class="review"><div id="stage"></div><div id="panel"></div></main>'
    return page("review " + batch, body,
                ["/three/three.min.js", "/three/OrbitControls.js", "/static/view.js"], data)


# The server ------------------------------------------------------------

class Handler(http.server.BaseHTTPRequestHandler):
    server_version = "gp-view/" + gppipe.VERSION
    root = None
    quiet = False

    def log_message(self, fmt, *args):
        if not self.quiet:
            sys.stderr.write("gp-view: %s %s\n" % (self.address_string(), gpcli.printable(fmt % args)))

    def send(self, status, body, content_type="text/html; charset=utf-8"):
        data = body.encode("utf-8") if isinstance(body, str) else body
        self.send_response(status)
        self.send_header("Content-Type", content_type)
        self.send_header("Content-Length", str(len(data)))
        self.send_header("Cache-Control", "no-store")
        self.send_header("X-Content-Type-Options", "nosniff")
        self.end_headers()
        if self.command != "HEAD":
            self.wfile.write(data)

    def fail(self, status, message, api):
        if api:
            self.send(status, json.dumps({"error": message}), "application/json")
        else:
            self.send(status, error_page(status, message))

    def parts(self):
        raw_path, _, raw_query = self.path.partition("?")
        path = urllib.parse.unquote(raw_path)
        query = {}
        for k, v in urllib.parse.parse_qsl(raw_query, keep_blank_values=True):
            query[k] = v
        return path, query

    def do_HEAD(self):
        self.do_GET()

    def do_GET(self):
        path, query = self.parts()
        api = path.startswith("/api/")
        try:
            self.route_get(path, query)
        except ViewError as e:
            self.fail(e.status, str(e), api)
        except gppipe.AddressError as e:
            self.fail(400, str(e), api)
        except gppipe.RootError as e:
            self.fail(403, str(e), api)
        except Exception as e:    # never a traceback in the page
            self.fail(500, "internal error: %s" % e, api)

    def route_get(self, path, query):
        root = self.root
        if ".." in path.split("/") or "\\" in path or "\0" in path:
            raise ViewError(400, 'a path with ".." cannot leave the served files')
        if path in ("/", "/browse"):
            return self.send(200, browse_page(root, query))
        if path == "/view":
            return self.send(200, viewer_page(root, query))
        if path == "/review":
            return self.send(200, review_page(root, query))
        if path == "/api/motion":
            levels = run_levels(query.get("run", ""))
            name = query.get("file") or default_file(root, levels)
            rank = query.get("rank")
            data = motion(root, levels, name, query.get("id") or None,
                          int(rank) if rank and rank.isdigit() else None)
            return self.send(200, json.dumps(data, separators=(",", ":")), "application/json")
        if path == "/api/choices":
            return self.send(200, json.dumps(batch_choices(root, query.get("batch", ""))),
                             "application/json")
        if path == "/api/records":
            levels = run_levels(query.get("run", ""))
            records = records_of(root, levels, query.get("file", ""))
            return self.send(200, json.dumps([{"id": r["id"], "fitness": r["fitness"], "rank": r["rank"]}
                                              for r in records]), "application/json")
        if path.startswith("/static/"):
            return self.static(SHARE_VIEW, path[len("/static/"):], None)
        if path.startswith("/three/"):
            name = path[len("/three/"):]
            if name not in THREE_FILES:
                raise ViewError(404, "no file %s among the three.js files served" % name)
            return self.static(THREE_DIR, THREE_FILES[name], name)
        raise ViewError(404, "no page %s" % path)

    def static(self, folder, name, served):
        if served is None and (not re.match(r"[A-Za-z0-9_-]+\.(js|css|png)\Z", name)
                               or not os.path.isfile(os.path.join(folder, name))):
            raise ViewError(404, "no file %s among the viewer's files" % name)
        types = {"js": "text/javascript; charset=utf-8", "css": "text/css; charset=utf-8",
                 "png": "image/png"}
        with open(os.path.join(folder, name), "rb") as f:
            data = f.read()
        self.send(200, data, types[name.rsplit(".", 1)[1]])

    def do_POST(self):
        path, _ = self.parts()
        try:
            if path != "/api/export":
                raise ViewError(405, "only /api/export takes a POST")
            if not self.headers.get("Content-Type", "").startswith("application/json"):
                raise ViewError(415, "export wants a JSON body")
            length = int(self.headers.get("Content-Length") or 0)
            if not 0 < length <= MAX_BODY:
                raise ViewError(413, "an export request is from 1 byte to %d bytes" % MAX_BODY)
            try:
                body = json.loads(self.rfile.read(length).decode("utf-8"))
            except (ValueError, UnicodeDecodeError):
                raise ViewError(400, "the export request is not JSON")
            picks = body.get("picks") if isinstance(body, dict) else None
            result = export_samples(self.root, picks)
            result.pop("path")
            self.send(200, json.dumps(result), "application/json")
        except ViewError as e:
            self.fail(e.status, str(e), True)
        except gppipe.AddressError as e:
            self.fail(400, str(e), True)
        except Exception as e:
            self.fail(500, "internal error: %s" % e, True)

    def do_PUT(self):
        self.fail(405, "the data root is read-only here but for export", True)

    do_DELETE = do_PATCH = do_PUT


class Server(socketserver.ThreadingMixIn, http.server.HTTPServer):
    daemon_threads = True
    allow_reuse_address = True


def serve(root, bind, port, quiet=False):
    handler = type("BoundHandler", (Handler,), {"root": root, "quiet": quiet})
    return Server((bind, port), handler)


# Self-contained export -------------------------------------------------

def read_asset(path):
    with open(path, encoding="utf-8") as f:
        return f.read()


def export_html(root, specs, out):
    """One HTML file with three.js, the viewer script and the motions inlined."""
    picks, motions = [], []
    for spec in specs:
        levels, name, ident = parse_pick(spec)
        name = name or default_file(root, levels)
        m = motion(root, levels, name, ident)
        motions.append(m)
        picks.append({"run": m["run"], "file": m["file"], "id": m["id"]})
    data = {"mode": "viewer" if len(picks) == 1 else "review", "picks": picks[:9],
            "embedded": True, "motions": motions[:9], "options": {}}
    scripts = [read_asset(os.path.join(THREE_DIR, THREE_FILES["three.min.js"])),
               read_asset(os.path.join(THREE_DIR, THREE_FILES["OrbitControls.js"])),
               read_asset(os.path.join(SHARE_VIEW, "view.js"))]
    title = "gp-view: " + ", ".join("%s %s" % (p["run"], p["id"]) for p in picks[:9])
    text = ['<!DOCTYPE html><html><head><meta charset="utf-8"><title>%s</title><style>%s</style>'
            '</head><body><header>%s</header>' % (esc(title), read_asset(os.path.join(SHARE_VIEW, "view.css")),
                                                 esc(title)),
            '<main id="%s" class="%s"><div id="stage"></div><div id="panel"></div></main>'
            % (data["mode"], data["mode"]),
            '<script id="gp-data" type="application/json">%s</script>' % json_for_html(data)]
    for s in scripts:
        text.append("<script>%s</script>" % s.replace("</script", "<\\/script"))
    text.append("</body></html>")

    def write(tmp):
        with open(tmp, "w", encoding="utf-8") as f:
            f.write("".join(text))
        os.chmod(tmp, 0o644)
    gpfile.replace(os.path.abspath(out), write)
    return picks


def start_address(root, text):
    """The URL path that opens ADDRESS: a run's viewer, a batch's review, a browse page."""
    levels = gpcli.parse_address(text, patterns=False)
    if len(levels) == RUN_LEVELS and levels[5] != gprun.DATA_RUN:
        return "/view?" + urllib.parse.urlencode({"run": text})
    if len(levels) == 5:
        return "/review?" + urllib.parse.urlencode({"batch": text})
    return "/browse?" + urllib.parse.urlencode({"addr": text})


def main(argv):
    p = gpcli.parser("gp-view", DESCRIPTION)
    p.add_argument("--bind", default="127.0.0.1", metavar="ADDR",
                   help="the address to listen on (default 127.0.0.1, this machine only)")
    p.add_argument("--port", type=int, default=8642, metavar="N",
                   help="the port (default 8642; 0 takes a free one)")
    p.add_argument("--export", metavar="PAGE", help="write a self-contained HTML page and exit")
    p.add_argument("-q", "--quiet", action="store_true", help="no request log on stderr")
    p.add_argument("address", nargs="*", metavar="ADDRESS")
    args = p.parse_args(argv)
    root = gppipe.data_root()
    gppipe.check_root(root)
    if args.export:
        if not args.address:
            raise gpcli.Failure("--export needs at least one ADDRESS", gpcli.USAGE)
        try:
            picks = export_html(root, args.address, args.export)
        except ViewError as e:
            raise gpcli.Failure(str(e))
        except gppipe.AddressError as e:
            raise gpcli.Failure(str(e), gpcli.USAGE)
        except OSError as e:
            raise gpcli.Failure("%s: %s" % (args.export, e.strerror))
        sys.stderr.write("gp-view: wrote %s (%d individual%s)\n"
                         % (args.export, len(picks), "" if len(picks) == 1 else "s"))
        return gpcli.OK
    if len(args.address) > 1:
        raise gpcli.Failure("one ADDRESS at most without --export", gpcli.USAGE)
    if not 0 <= args.port <= 65535:
        raise gpcli.Failure("--port needs a number from 0 to 65535", gpcli.USAGE)
    start = start_address(root, args.address[0]) if args.address else "/"
    if args.bind not in ("127.0.0.1", "localhost", "::1"):
        gpcli.warn("warning: listening on %s: anyone who can reach this machine can read "
                   "the data root %s and write samples files into it" % (args.bind, root))
    try:
        server = serve(root, args.bind, args.port, args.quiet)
    except OSError as e:
        raise gpcli.Failure("cannot listen on %s port %d: %s" % (args.bind, args.port, e.strerror))
    host, port = server.server_address[:2]
    shown = "[%s]" % host if ":" in host else host
    print("gp-view: serving %s at http://%s:%d%s" % (root, shown, port, start), flush=True)
    try:
        server.serve_forever()
    except KeyboardInterrupt:
        pass
    finally:
        server.server_close()
    return gpcli.OK
