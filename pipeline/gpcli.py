"""What the data-root tools share: option parsing, messages, exit codes."""

import argparse
import os
import sys

import gppipe

OK, FAILURE, USAGE = 0, 1, 2


class Failure(Exception):
    """An error to report as "TOOL: message" with an exit status."""

    def __init__(self, message, status=FAILURE):
        super().__init__(message)
        self.status = status


class Parser(argparse.ArgumentParser):
    """argparse, but bad usage is reported as "TOOL: message" (exit 2)."""

    def error(self, message):
        sys.stderr.write("%s: %s\n" % (self.prog, printable(message)))
        self.print_usage(sys.stderr)
        sys.exit(USAGE)


def parser(prog, description, epilog=None):
    gppipe.PROG = prog
    p = Parser(prog=prog, description=description, epilog=epilog,
               formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--version", action="version",
                   version="%s (gp toolkit) %s" % (prog, gppipe.VERSION))
    return p


def printable(text):
    """Control characters (from a bad address, say) as \\xNN, so a message
    cannot move the cursor or clear the screen."""
    return "".join("\\x%02x" % ord(c) if ord(c) < 0x20 or ord(c) == 0x7f else c
                   for c in str(text))


def warn(message):
    sys.stderr.write("%s: %s\n" % (gppipe.PROG, printable(message)))


def parse_address(text, patterns=True):
    try:
        return gppipe.parse(text, patterns)
    except gppipe.AddressError as e:
        raise Failure(str(e), USAGE)


def ask(question):
    """Ask on stderr, read one answer from stdin; True for yes."""
    sys.stderr.write("%s: %s? " % (gppipe.PROG, question))
    sys.stderr.flush()
    answer = sys.stdin.readline()
    return answer.strip().lower() in ("y", "yes")


def run(main, argv=None):
    """Run a tool's main and turn its failures into messages and exit codes."""
    try:
        status = main(sys.argv[1:] if argv is None else argv)
    except Failure as e:
        warn(str(e))
        status = e.status
    except (gppipe.RootError, gppipe.AddressError) as e:
        # An AddressError that parse_address did not catch is a path that
        # leads out of the data root (gppipe.confine): a failure, not usage.
        warn(str(e))
        status = FAILURE
    except KeyboardInterrupt:
        status = 130
    except BrokenPipeError:
        # The reader went away (pls | head); that is not an error.
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        status = OK
    try:
        sys.stdout.flush()
    except BrokenPipeError:
        pass
    return status
