#!/usr/bin/python3
"""maxrss.py OUT COMMAND [ARG ...]: runs COMMAND with its standard output in
OUT and prints the largest resident set of the command (its own and its
children's) in MB, from the kernel's accounting (getrusage)."""
import resource
import subprocess
import sys

with open(sys.argv[1], "wb") as out:
    status = subprocess.run(sys.argv[2:], stdout=out).returncode
if status:
    sys.exit("maxrss.py: %s exited with status %d" % (sys.argv[2], status))
print("%.1f" % (resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024.0))
