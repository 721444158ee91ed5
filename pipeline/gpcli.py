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


def escaped(name):
    """A file or directory name as printed: control characters (C0, DEL and
    C1), bytes that are not UTF-8 and the backslash itself as \\xNN or
    \\\\, so a name can neither drive the terminal nor forge a line."""
    out = []
    for c in str(name):
        o = ord(c)
        if c == "\\":
            out.append("\\\\")
        elif o < 0x20 or 0x7f <= o <= 0x9f:
            out.append("\\x%02x" % o)
        elif 0xdc80 <= o <= 0xdcff:
            # A byte os.fsdecode could not decode (surrogateescape).
            out.append("\\x%02x" % (o - 0xdc00))
        else:
            out.append(c)
    return "".join(out)


def warn(message):
    sys.stderr.write("%s: %s\n" % (gppipe.PROG, printable(message)))


def parse_address(text, patterns=True):
    try:
        return gppipe.parse(text, patterns)
    except gppipe.AddressError as e:
        raise Failure(str(e), USAGE)


def ask(question):
    """Ask on stderr, read one answer from stdin; True for yes.  A closed
    or unreadable stdin answers no."""
    sys.stderr.write("%s: %s? " % (gppipe.PROG, printable(question)))
    sys.stderr.flush()
    try:
        answer = sys.stdin.readline() if sys.stdin is not None else ""
    except (OSError, ValueError, UnicodeDecodeError):
        answer = ""
    if not answer.endswith("\n"):
        sys.stderr.write("\n")
    return answer.strip().lower() in ("y", "yes")


def _quiet_stdout():
    """Point stdout at /dev/null, so nothing more is written (nor flushed
    at exit) to a reader that is gone or a device that is full."""
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
    except (OSError, ValueError, AttributeError):
        pass


def run(main, argv=None):
    """Run a tool's main and turn its failures into one-line messages and
    exit codes: never a traceback."""
    try:
        status = main(sys.argv[1:] if argv is None else argv)
        if sys.stdout is not None:
            sys.stdout.flush()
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
        _quiet_stdout()
        status = OK
    except OSError as e:
        what = e.filename if e.filename is not None else "write error"
        warn("%s: %s" % (what, e.strerror or e))
        _quiet_stdout()
        status = FAILURE
    except Exception as e:  # noqa: BLE001 - a message, not a traceback
        warn("internal error: %s: %s" % (type(e).__name__, e))
        _quiet_stdout()
        status = FAILURE
    return status
