"""pls: list the data-root directories that match pipeline addresses."""

import argparse
import os
import sys

import gpcli
import gppipe

DESCRIPTION = """\
List the directories of the data root that match pipeline addresses, one
per line, sorted.  Without an address, list every directory at every level.
The data root is $GP_DATA_ROOT (default $HOME/gp-data); see gp-address(7)."""


def main(argv):
    p = gpcli.parser("pls", DESCRIPTION)
    p.add_argument("-p", dest="paths", action="store_true",
                   help="print full paths instead of addresses")
    p.add_argument("-f", dest="files", action="store_true",
                   help="also list the files in each directory")
    p.add_argument("-s", dest="sizes", action="store_true",
                   help="print the size of each directory (and file)")
    p.add_argument("-e", dest="empty", action="store_true",
                   help='mark directories that hold no file with "empty"')
    p.add_argument("--complete", metavar="PREFIX", help=argparse.SUPPRESS)
    p.add_argument("addresses", nargs="*", metavar="ADDRESS")
    args = p.parse_args(argv)

    root = gppipe.data_root()
    if args.complete is not None:
        for line in gppipe.complete(root, args.complete):
            print(line)
        return gpcli.OK

    patterns = [(text, gpcli.parse_address(text)) for text in args.addresses]
    gppipe.check_root(root)
    status = gpcli.OK
    if not patterns:
        found = gppipe.descendants(root)
        if not found:
            gpcli.warn("the data root %s holds no directory" % root)
            status = gpcli.FAILURE
    else:
        found = set()
        for text, levels in patterns:
            matched = gppipe.match(root, levels)
            if not matched:
                gpcli.warn("no directory matches %s" % text)
                status = gpcli.FAILURE
            found.update(matched)
        found = sorted(found)

    out = sys.stdout
    for levels in found:
        path = os.path.join(root, *levels)
        label = gpcli.escaped(path if args.paths else gppipe.format_address(levels))
        line = label
        if args.sizes:
            line = gppipe.human_size(gppipe.tree_size(path)) + "\t" + line
        if args.empty and gppipe.is_empty(path):
            line += "\tempty"
        out.write(line + "\n")
        if args.files:
            for name in gppipe.files(root, levels):
                line = label + "/" + gpcli.escaped(name)
                if args.sizes:
                    size = os.lstat(os.path.join(path, name)).st_size
                    line = gppipe.human_size(size) + "\t" + line
                out.write(line + "\n")
    return status
