"""gp-tui: a curses browser of characters, batches, runs and their files."""

import curses
import os
import shlex
import subprocess

import gpcli
import gppipe
import gprun

DESCRIPTION = """\
Browse the evolutions in the data root: characters, their batches, the
runs of a batch with their progress, and the files of a run.  ADDRESS
(a character, batch or run address) opens that place directly.

The screen re-reads the data root by itself every few seconds (--refresh),
so a running batch can be watched.

keys: up/down or j/k move, enter/o open, left/h/backspace go back,
s re-reads the data root, q quits (in a file view, q goes back)."""

REFRESH_SECONDS = 3

HELP = "enter/o open  h/left back  s refresh  q quit"
VIEW_LIMIT = 4 * 1024 * 1024


class View:
    """A titled list of items; the header lines sit above the list."""

    def __init__(self, root):
        self.root = root
        self.title = ""
        self.header = []
        self.items = []          # (label, key)
        self.selected = 0
        self.top = 0
        self.reload()

    def reload(self):
        pass

    def refresh(self):
        """Re-read the data, keeping the cursor on the same item."""
        key = self.items[self.selected][1] if self.items else None
        self.reload()
        keys = [k for _, k in self.items]
        self.selected = keys.index(key) if key in keys else min(self.selected,
                                                                 max(len(keys) - 1, 0))

    def open(self, key):
        return None


class CharactersView(View):
    def reload(self):
        self.title = "characters in %s" % self.root
        self.items = []
        for job, sequence, character in gprun.characters(self.root):
            count = len(gprun.batches(self.root, job, sequence, character))
            address = gppipe.format_address((job, sequence, gprun.EVOLUTION, character))
            self.items.append(("%-50s %d batch%s" % (address, count, "" if count == 1 else "es"),
                               (job, sequence, character)))
        self.header = [] if self.items else ["no evolutions yet (nothing matches +:+:evolution:+)"]

    def open(self, key):
        return BatchesView(self.root, *key)


class BatchesView(View):
    def __init__(self, root, job, sequence, character):
        self.levels = (job, sequence, gprun.EVOLUTION, character)
        super().__init__(root)

    def reload(self):
        self.title = gppipe.format_address(self.levels)
        self.header = ["batches"]
        self.items = []
        for batch in gprun.batches(self.root, self.levels[0], self.levels[1], self.levels[3]):
            levels = self.levels + (batch,)
            started = gprun.read_text(os.path.join(self.root, *levels, gprun.DATA_RUN,
                                                   "config", "text", "started.txt")).strip()
            count = len(gprun.runs(self.root, levels))
            self.items.append(("%-12s %3d run%s  started %s" % (
                batch, count, " " if count == 1 else "s", started.splitlines()[0]
                if started else "-"), levels))

    def open(self, key):
        return BatchView(self.root, key)


class BatchView(View):
    def __init__(self, root, levels):
        self.levels = tuple(levels)
        super().__init__(root)

    def reload(self):
        batch = gprun.Batch(self.root, self.levels)
        self.title = gppipe.format_address(self.levels)
        description = batch.description.splitlines() or ["-"]
        self.header = ["description: " + description[0]]
        self.header += ["             " + line for line in description[1:5]]
        finished = sum(1 for name, done, total, _ in batch.runs
                       if name in batch.complete or
                       (done is not None and total is not None and done >= total))
        bests = [best for _, _, _, best in batch.runs if best is not None]
        self.header += [
            "started:     " + (batch.started.splitlines()[0] if batch.started else "-"),
            "generations: " + ("?" if batch.total is None else str(batch.total)),
            "runs:        %s, %d finished, best fitness %s" % (
                str(len(batch.runs)) if batch.planned == len(batch.runs)
                else "%d of %d planned" % (len(batch.runs), batch.planned),
                finished, "%.6g" % max(bests) if bests else "-"),
            "",
        ]
        self.items = [("%-12s %s%s" % (name, gprun.format_progress(done, total, best),
                                       "  complete (stopFitness reached)" if name in batch.complete else ""), name)
                      for name, done, total, best in batch.runs]
        self.items += [("%-12s not started" % name, None) for name in batch.waiting]
        if os.path.isdir(os.path.join(self.root, *self.levels, gprun.DATA_RUN)):
            self.items.append(("%-12s config, programs, statistics" % gprun.DATA_RUN,
                               gprun.DATA_RUN))

    def open(self, key):
        if key is None:
            return None         # a run not started has no files yet
        return FilesView(self.root, self.levels + (key,))


class FilesView(View):
    def __init__(self, root, levels):
        self.levels = tuple(levels)
        super().__init__(root)

    def reload(self):
        self.title = gppipe.format_address(self.levels)
        self.header = ["files"]
        self.items = []
        for levels in gppipe.descendants(self.root, self.levels, warn=None):
            if len(levels) != gppipe.DEPTH:
                continue
            folder = os.path.join(self.root, *levels)
            where = ":".join(levels[len(self.levels):])
            for name in gppipe.files(self.root, levels, warn=None):
                path = os.path.join(folder, name)
                try:
                    size = gppipe.human_size(os.path.getsize(path))
                except OSError:
                    size = "?"
                self.items.append(("%-40s %6s" % (where + "/" + name, size), path))
        if not self.items:
            self.header.append("(no files yet)")

    def open(self, key):
        return TextView(self.root, key)


class TextView(View):
    """A file shown like a pager; the lines are the items."""

    def __init__(self, root, path):
        self.path = path
        super().__init__(root)

    def reload(self):
        try:
            folder = gppipe.from_path(self.root, os.path.dirname(self.path))
            self.title = gppipe.format_address(folder) + "/" + os.path.basename(self.path)
        except gppipe.RootError:
            self.title = self.path
        try:
            with open(self.path, "rb") as f:
                data = f.read(VIEW_LIMIT)
        except OSError as e:
            data = ("cannot read: %s" % e.strerror).encode()
        if b"\0" in data[:8192]:
            lines = ["(binary file, %d bytes)" % os.path.getsize(self.path)]
        else:
            lines = data.decode("utf-8", "replace").expandtabs().splitlines()
        self.items = [(line, n) for n, line in enumerate(lines)]
        self.header = []


def start_views(root, levels):
    """The stack of views leading to the place an address names."""
    views = [CharactersView(root)]
    if len(levels) >= 4:
        views.append(BatchesView(root, levels[0], levels[1], levels[3]))
    if len(levels) >= 5:
        views.append(BatchView(root, levels[:5]))
    if len(levels) >= 6:
        views.append(FilesView(root, levels[:6]))
    return views


def put(screen, row, col, text, attr=0):
    height, width = screen.getmaxyx()
    if 0 <= row < height and col < width - 1:
        try:
            screen.addnstr(row, col, text, width - 1 - col, attr)
        except curses.error:
            pass


def draw(screen, view):
    screen.erase()
    height, width = screen.getmaxyx()
    put(screen, 0, 0, ("gp-tui  " + view.title).ljust(width), curses.A_REVERSE)
    row = 1
    for line in view.header:
        put(screen, row, 0, line, curses.A_BOLD)
        row += 1
    rows = max(height - row - 1, 1)
    pager = isinstance(view, TextView)
    if pager:
        view.top = view.selected        # in a pager the cursor is the top line
    elif view.selected < view.top:
        view.top = view.selected
    elif view.selected >= view.top + rows:
        view.top = view.selected - rows + 1
    for n, (label, _) in enumerate(view.items[view.top:view.top + rows]):
        index = view.top + n
        attr = curses.A_REVERSE if index == view.selected and not pager else 0
        put(screen, row + n, 0, ("  " if pager else "> " if attr else "  ") + label, attr)
    status = "q back  j/k scroll  space/b page" if pager else HELP
    put(screen, height - 1, 0, status.ljust(width), curses.A_REVERSE)
    screen.refresh()


def page_with(pager, path, screen):
    """Show a file with $PAGER; False when it cannot be started."""
    curses.def_prog_mode()
    curses.endwin()
    try:
        subprocess.call(shlex.split(pager) + [path])
        ok = True
    except OSError:
        ok = False
    curses.reset_prog_mode()
    screen.refresh()
    return ok


def loop(screen, views, refresh=REFRESH_SECONDS):
    curses.curs_set(0)
    # getch waits at most this long; then the view is read again.
    screen.timeout(int(refresh * 1000) if refresh > 0 else -1)
    while True:
        view = views[-1]
        draw(screen, view)
        key = screen.getch()
        if key == -1:
            view.refresh()
            continue
        height = screen.getmaxyx()[0]
        page = max(height - len(view.header) - 2, 1)
        pager = isinstance(view, TextView)
        last = max(len(view.items) - (page if pager else 1), 0)
        if key == ord("q"):
            if not pager:
                return
            views.pop()
        elif key in (curses.KEY_DOWN, ord("j")):
            view.selected = min(view.selected + 1, last)
        elif key in (curses.KEY_UP, ord("k")):
            view.selected = max(view.selected - 1, 0)
        elif key in (curses.KEY_NPAGE, ord(" ")):
            view.selected = min(view.selected + page, last)
        elif key in (curses.KEY_PPAGE, ord("b")):
            view.selected = max(view.selected - page, 0)
        elif key in (curses.KEY_HOME, ord("g")):
            view.selected = 0
        elif key in (curses.KEY_END, ord("G")):
            view.selected = last
        elif key == ord("s"):
            view.refresh()
        elif key in (curses.KEY_LEFT, ord("h"), curses.KEY_BACKSPACE, 127, 27):
            if len(views) > 1:
                views.pop()
        elif key in (curses.KEY_RIGHT, ord("l"), ord("o"), 10, 13, curses.KEY_ENTER):
            if pager or not view.items:
                continue
            opened = view.open(view.items[view.selected][1])
            if isinstance(opened, TextView) and os.environ.get("PAGER"):
                if page_with(os.environ["PAGER"], opened.path, screen):
                    continue
            if opened is not None:
                views.append(opened)


def main(argv):
    p = gpcli.parser("gp-tui", DESCRIPTION)
    p.add_argument("--refresh", type=float, default=REFRESH_SECONDS, metavar="SECONDS",
                   help="re-read the data root every SECONDS (default %d; 0: only on s)"
                   % REFRESH_SECONDS)
    p.add_argument("address", nargs="?", metavar="ADDRESS")
    args = p.parse_args(argv)
    if args.refresh < 0:
        raise gpcli.Failure("--refresh needs 0 or more seconds", gpcli.USAGE)
    root = gppipe.data_root()
    levels = gpcli.parse_address(args.address, patterns=False) if args.address else ()
    if levels and (len(levels) < 4 or len(levels) > 6 or levels[2] != gprun.EVOLUTION):
        raise gpcli.Failure("ADDRESS must name a character, batch or run under "
                            "Job:Sequence:evolution", gpcli.USAGE)
    gppipe.check_root(root)
    if levels and not os.path.isdir(gppipe.to_path(root, levels)):
        raise gpcli.Failure("no directory matches %s" % args.address)
    os.environ.setdefault("ESCDELAY", "25")
    views = start_views(root, levels)
    try:
        curses.wrapper(loop, views, args.refresh)
    except curses.error as e:
        raise gpcli.Failure("cannot run the screen on this terminal (TERM=%s): %s"
                            % (os.environ.get("TERM", ""), e))
    return gpcli.OK
