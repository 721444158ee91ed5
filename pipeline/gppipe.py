"""Pipeline addresses and the data root.

An address names a directory of the data root by its levels:

    Job:Sequence:Category:Character.Batch:Run:Section:Format

Levels are joined by ":" except Character and Batch, which are joined by
".".  A "+" inside a level matches any run of characters (also none).  A
shorter address names a shallower directory.  Files live only in the
eighth level.

An address is handled here as a tuple of level names.  Every function that
touches the disk takes the data root; data_root() finds it.  Symbolic
links inside the root are followed as long as they lead to a place inside
the root; links leading outside are skipped with a warning, so nothing is
ever reached outside the root.
"""

import os
import re
import sys


def _version():
    """The toolkit's version, from the one VERSION file: beside pipeline/ in
    the source tree, in share/gp installed."""
    here = os.path.dirname(os.path.realpath(__file__))
    try:
        with open(os.path.join(here, "..", "VERSION"), encoding="ascii") as f:
            return f.read().strip()
    except OSError:
        return "unknown"


VERSION = _version()
LEVELS = ("job", "sequence", "category", "character", "batch", "run",
          "section", "format")
DEPTH = len(LEVELS)
CHARACTER, BATCH = 3, 4        # indexes of the two levels joined by "."

# The tool name used in warnings; the command-line tools set it.
PROG = os.path.basename(sys.argv[0]) if sys.argv and sys.argv[0] else "gppipe"

_NAME = re.compile(r"[A-Za-z0-9_-]+\Z")
_PATTERN = re.compile(r"[A-Za-z0-9_+-]+\Z")
_BAD_CHAR = re.compile(r"[^A-Za-z0-9_+-]")


class AddressError(ValueError):
    """A malformed address; the message names the address and the level."""

    def __init__(self, text, problem):
        super().__init__('address "%s": %s' % (text, problem))


class RootError(Exception):
    """The data root is missing, or a path lies outside it."""


def data_root(environ=None):
    """The data root: $GP_DATA_ROOT, or $HOME/gp-data when unset or empty."""
    environ = os.environ if environ is None else environ
    root = environ.get("GP_DATA_ROOT") or os.path.join(
        environ.get("HOME") or os.path.expanduser("~"), "gp-data")
    return os.path.abspath(root)


def check_root(root):
    """Raise RootError unless the data root is an existing directory."""
    if not os.path.isdir(root):
        raise RootError("data root %s does not exist (set GP_DATA_ROOT)" % root)


# The layout of a run directory, NAME and path relative to the run, as
# lib/gp/rundir.cc defines it (gp-address --layout prints the same lines;
# tests/python/test_gppipe.py holds them equal).
RUN_LAYOUT = (
    ("syntax", "syntax/text"),
    ("statistics", "statistics/text"),
    ("raw", "raw/text"),
    ("population", "syntax/text/population.sx"),
    ("best", "syntax/text/best.sx"),
    ("final", "syntax/text/final.sx"),
    ("penalty", "statistics/text/penalty.txt"),
    ("table", "statistics/text/table.txt"),
    ("config", "raw/text/config.cfg"),
    ("seed", "raw/text/seed.txt"),
    ("character", "raw/text/character.sx"),
    ("complete", "raw/text/complete.txt"),
    ("log", "raw/text/log.txt"),
    ("samples", "raw/text/samples.sx"),
    ("errors", "raw/text/errors.txt"),
    ("lock", "raw/text/lock"),
    ("tmp", "raw/text/tmp"),
)
_GEN_FILE = re.compile(r"gen-([0-9]{1,9})\.sx\Z")


def run_file(run_dir, name):
    """The path of a named place of a run (RUN_LAYOUT)."""
    return os.path.join(run_dir, *dict(RUN_LAYOUT)[name].split("/"))


def generation_of(file_name):
    """The generation of a "gen-NNN.sx" name (digits only), else 0."""
    m = _GEN_FILE.match(file_name)
    return int(m.group(1)) if m else 0


def level_label(index):
    return "level %d (%s)" % (index + 1, LEVELS[index])


def _check_level(text, index, name, patterns):
    where = level_label(index)
    if name == "":
        raise AddressError(text, where + " is empty")
    if ".." in name:
        raise AddressError(text, where + ' is "..": an address cannot leave the data root')
    if "/" in name:
        raise AddressError(text, where + ' contains "/": levels are names, not paths')
    if "." in name:
        raise AddressError(text, where + ' contains ".": only the character and '
                           'the batch are joined by "."')
    if "+" in name and not patterns:
        raise AddressError(text, where + ' has the wildcard "+", but one '
                           'directory is needed here')
    if not _PATTERN.match(name):
        bad = _BAD_CHAR.search(name).group()
        raise AddressError(text, '%s has a bad character "%s": names use '
                           'letters, digits, "-" and "_"%s'
                           % (where, bad, ' and the wildcard "+"' if patterns else ""))


def parse(text, patterns=True):
    """Split an address into a tuple of level names, checking each level.

    With patterns=False a "+" is refused, for addresses that must name one
    directory.  Raises AddressError saying which level is wrong.
    """
    if text == "":
        raise AddressError(text, "it is empty")
    fields = text.split(":")
    joined = len(fields) > CHARACTER and "." in fields[CHARACTER]
    count = len(fields) + (1 if joined else 0)
    if count > DEPTH:
        raise AddressError(text, "it has %d levels; an address has at most %d "
                           "(Job:Sequence:Category:Character.Batch:Run:Section:Format)"
                           % (count, DEPTH))
    levels = []
    for n, field in enumerate(fields):
        index = len(levels)
        if n == CHARACTER and ".." not in field and "/" not in field and "." in field:
            character, _, batch = field.partition(".")
            _check_level(text, CHARACTER, character, patterns)
            _check_level(text, BATCH, batch, patterns)
            levels += [character, batch]
            continue
        if n == CHARACTER + 1 and not joined:
            raise AddressError(text, '%s is missing: join it to the character '
                               'with "." (as in biped.batch-001), not ":"'
                               % level_label(BATCH))
        _check_level(text, index, field, patterns)
        levels.append(field)
    return tuple(levels)


def format_address(levels):
    """The address text of a tuple of level names."""
    levels = list(levels)
    if len(levels) > BATCH:
        levels[CHARACTER:BATCH + 1] = [levels[CHARACTER] + "." + levels[BATCH]]
    return ":".join(levels)


def has_pattern(levels):
    return any("+" in name for name in levels)


def is_name(name):
    """True for a directory name that an address can spell."""
    return bool(_NAME.match(name))


def to_path(root, levels):
    """The path of the directory an address names (no wildcards)."""
    for index, name in enumerate(levels):
        if not is_name(name):
            raise AddressError(format_address(levels),
                               "%s is not a plain name" % level_label(index))
    return os.path.join(root, *levels)


def inside(real_root, real_path):
    return real_path == real_root or real_path.startswith(real_root.rstrip(os.sep) + os.sep)


def from_path(root, path):
    """The level tuple of a directory path inside the root."""
    real_root = os.path.realpath(root)
    real = os.path.realpath(path)
    if not inside(real_root, real):
        raise RootError("%s is outside the data root %s" % (path, root))
    rel = os.path.relpath(real, real_root)
    levels = () if rel == "." else tuple(rel.split(os.sep))
    if len(levels) > DEPTH:
        raise RootError("%s is deeper than the eight levels of the data root" % path)
    for index, name in enumerate(levels):
        if not is_name(name):
            raise RootError('%s: %s "%s" is not a name an address can spell'
                            % (path, level_label(index), name))
    return levels


def confine(root, path):
    """The real path of `path`, which must stay inside the real data root.

    Every tool that reads or writes the data root resolves its paths
    through here: symbolic links are followed, and a path that then leaves
    the root raises AddressError naming the address and the link that leads
    out.  `path` may name something not yet created; relative paths are
    taken from `root`.
    """
    real_root = os.path.realpath(root)
    full = os.path.join(root, path)
    real = os.path.realpath(full)
    if inside(real_root, real):
        return real
    rel = os.path.relpath(os.path.abspath(full), os.path.abspath(root))
    parts = [] if rel == "." else rel.split(os.sep)
    address = (format_address(parts) if parts and ".." not in parts
               and all(is_name(p) for p in parts) else full)
    step = os.path.abspath(root)
    for part in parts:
        step = os.path.join(step, part)
        if os.path.islink(step) and not inside(real_root, os.path.realpath(step)):
            raise AddressError(address, "symbolic link %s leads outside the data "
                               "root (to %s)" % (step, os.path.realpath(step)))
    raise AddressError(address, "%s lies outside the data root %s" % (full, root))


_warned = set()


def warn_escape(levels):
    """Say once per name that a link leading outside the root is skipped."""
    text = format_address(levels)
    if text not in _warned:
        _warned.add(text)
        sys.stderr.write("%s: warning: skipping %s: symbolic link leads outside "
                         "the data root\n" % (PROG, text))


def _reachable(real_root, path, is_link):
    return not is_link or inside(real_root, os.path.realpath(path))


def _entries(root, levels, keep, warn):
    """Sorted names of the entries of one directory that keep() accepts,
    leaving out (with a warning) links that lead outside the root."""
    real_root = os.path.realpath(root)
    try:
        entries = list(os.scandir(os.path.join(root, *levels)))
    except OSError:
        return []
    found = []
    for entry in entries:
        if not keep(entry):
            continue
        if not _reachable(real_root, entry.path, entry.is_symlink()):
            if warn:
                warn(tuple(levels) + (entry.name,))
            continue
        found.append(entry.name)
    return sorted(found)


def children(root, parent, warn=warn_escape):
    """Sorted names of the subdirectories of a directory that addresses can spell."""
    return _entries(root, parent, lambda e: is_name(e.name) and e.is_dir(), warn)


def files(root, levels, warn=warn_escape):
    """Sorted names of the files (not directories) in one directory."""
    return _entries(root, levels, lambda e: not e.is_dir(), warn)


def level_regex(pattern):
    """A compiled regex that matches a whole name against one level pattern."""
    return re.compile("".join(".*" if c == "+" else re.escape(c) for c in pattern) + r"\Z")


def match(root, levels, warn=warn_escape):
    """Sorted level tuples of the directories that an address matches."""
    check_root(root)
    real_root = os.path.realpath(root)
    found = [()]
    for pattern in levels:
        deeper = []
        if "+" in pattern:
            regex = level_regex(pattern)
            for parent in found:
                deeper += [parent + (name,) for name in children(root, parent, warn)
                           if regex.match(name)]
        else:
            for parent in found:
                path = os.path.join(root, *parent, pattern)
                if not os.path.isdir(path):
                    continue
                if not _reachable(real_root, path, os.path.islink(path)):
                    if warn:
                        warn(parent + (pattern,))
                    continue
                deeper.append(parent + (pattern,))
        found = deeper
    return sorted(found)


def descendants(root, levels=(), warn=warn_escape):
    """All directories below one directory, in sorted (tree) order."""
    found = []
    if len(levels) >= DEPTH:
        return found
    for name in children(root, levels, warn):
        below = tuple(levels) + (name,)
        found.append(below)
        found += descendants(root, below, warn)
    return found


def complete(root, prefix):
    """Completions of a partly typed address, one level at a time.

    Earlier levels may hold wildcards; the last, partly typed level is
    completed with the names found under every directory they match.  A
    completion ends with the separator of the next level, if any.
    """
    fields = prefix.split(":")
    done, partial = fields[:-1], fields[-1]
    head = "".join(field + ":" for field in done)
    try:
        if len(done) == CHARACTER and "." in partial:
            character, _, partial = partial.partition(".")
            done_levels = parse(":".join(done + [character]))
            head += character + "."
        else:
            done_levels = parse(":".join(done)) if done else ()
            if len(done_levels) != len(done) + (1 if len(done) > CHARACTER else 0):
                return []
        depth = len(done_levels)
        if depth >= DEPTH or (partial and not _PATTERN.match(partial)):
            return []
        parents = match(root, done_levels, warn=None)
    except (AddressError, RootError):
        return []
    regex = level_regex(partial + "+")
    names = set()
    for parent in parents:
        names.update(n for n in children(root, parent, warn=None) if regex.match(n))
    sep = "." if depth == CHARACTER else (":" if depth < DEPTH - 1 else "")
    return sorted(head + name + sep for name in names)


def tree_size(path):
    """Apparent size in bytes of the files below a directory (links not followed)."""
    total = 0
    for top, _dirs, names in os.walk(path):
        for name in names:
            try:
                total += os.lstat(os.path.join(top, name)).st_size
            except OSError:
                pass
    return total


def is_empty(path):
    """True when no file lies anywhere below a directory."""
    for _top, _dirs, names in os.walk(path):
        if names:
            return False
    return True


def human_size(nbytes):
    """A size as du -h prints it: rounded up, one decimal below ten."""
    if nbytes < 1024:
        return "%d" % nbytes
    value = float(nbytes)
    for unit in "KMGTPE":
        value /= 1024
        tenths = -(-value * 10 // 1)
        if tenths < 100:
            return "%d.%d%s" % (tenths // 10, tenths % 10, unit)
        whole = -(-value // 1)
        if whole < 1024:
            return "%d%s" % (whole, unit)
    return "%dE" % whole
