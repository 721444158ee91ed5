"""prm: remove the data-root directories that match pipeline addresses."""

import fcntl
import os
import re
import shutil

import gpcli
import gppipe

DESCRIPTION = """\
Remove the directories of the data root that the addresses match, with
everything in them.  Nothing is removed unless every address matches; the
data root itself and anything outside it are never removed.  A matched
symbolic link is removed, not the directory it leads to.  Removing whole
batches or more (a batch, a character, ... a job) is asked about first,
unless -f.  See prm(1)."""

# Directories this many levels deep or less (Job ... Character.Batch) hold
# whole batches.
BATCH_LEVELS = 5


def main(argv):
    p = gpcli.parser("prm", DESCRIPTION)
    p.add_argument("-n", dest="dry_run", action="store_true",
                   help="show what would be removed, remove nothing")
    p.add_argument("-i", dest="interactive", action="store_true",
                   help="ask before removing each directory")
    p.add_argument("-v", dest="verbose", action="store_true",
                   help="list each directory removed")
    p.add_argument("-f", dest="force", action="store_true",
                   help="remove whole batches and more without asking")
    p.add_argument("addresses", nargs="+", metavar="ADDRESS")
    args = p.parse_args(argv)

    patterns = [(text, gpcli.parse_address(text)) for text in args.addresses]
    root = gppipe.data_root()
    gppipe.check_root(root)
    found, missing = set(), []
    for text, levels in patterns:
        matched = gppipe.match(root, levels)
        if not matched:
            missing.append(text)
        found.update(matched)
    for text in missing[:-1]:
        gpcli.warn("no directory matches %s" % text)
    if missing:
        raise gpcli.Failure("no directory matches %s; nothing removed" % missing[-1])

    # A directory inside another one that goes is removed with it.
    found = sorted(found)
    doomed = [d for d in found if not any(d[:n] in found for n in range(1, len(d)))]

    real_root = os.path.realpath(root)
    # One question before whole batches or more go (rm -I, not rm -i).
    whole = [levels for levels in doomed
             if 0 < len(levels) <= BATCH_LEVELS
             and not os.path.islink(os.path.join(root, *levels))
             and os.path.realpath(os.path.join(root, *levels)) != real_root]
    if whole and not (args.force or args.dry_run or args.interactive):
        names = [gppipe.format_address(levels) for levels in whole]
        shown = ", ".join(names[:3]) + (" and %d more" % (len(names) - 3) if len(names) > 3 else "")
        if not gpcli.ask("remove %d %s holding whole batches (%s)"
                         % (len(names), "directory" if len(names) == 1 else "directories", shown)):
            raise gpcli.Failure("nothing removed (-f removes without asking)")
    status = gpcli.OK
    for levels in doomed:
        address = gppipe.format_address(levels)
        path = os.path.join(root, *levels)
        if not levels or os.path.realpath(path) == real_root:
            gpcli.warn("refusing to remove the data root (%s)" % address)
            status = gpcli.FAILURE
            continue
        if args.dry_run:
            print("would remove %s" % gpcli.escaped(address))
            continue
        if args.interactive and not gpcli.ask("remove %s" % address):
            continue
        try:
            if os.path.islink(path):
                os.unlink(path)
            else:
                shutil.rmtree(path)
        except OSError as e:
            gpcli.warn("cannot remove %s: %s" % (address, e.strerror or e))
            status = gpcli.FAILURE
            continue
        if args.verbose:
            print("removed %s" % gpcli.escaped(address), flush=True)
    if not args.dry_run:
        prune_binaries(root)
    return status


def prune_binaries(root):
    """Remove the stored tool binaries no batch links to any more (see
    gp-batch(1)), under the store's lock, as gp-batch takes it."""
    store = os.path.join(root, ".binaries")
    if not os.path.isdir(store) or os.path.islink(store):
        return
    try:
        with open(os.path.join(store, "lock"), "a") as lock:
            fcntl.flock(lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
            for entry in os.scandir(store):
                if (re.fullmatch(r"[0-9a-f]{64}", entry.name) and entry.is_file(follow_symlinks=False)
                        and entry.stat(follow_symlinks=False).st_nlink == 1):
                    os.unlink(entry.path)
    except OSError:
        # In use by a gp-batch setting up (or not ours to touch): next time.
        pass
