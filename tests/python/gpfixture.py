"""Helpers the tests share: a throw-away data root and the real tools."""

import os
import shutil
import subprocess
import sys
import tempfile
import unittest

TOP = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BIN = os.path.join(TOP, "bin")
sys.path.insert(0, os.path.join(TOP, "pipeline"))

# The toolkit's version, as every tool's --version prints it.
with open(os.path.join(TOP, "VERSION")) as _f:
    VERSION = _f.read().strip()

BATCH = "motionSynthesis:development:evolution:biped.batch-001"


def write(path, text):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w") as f:
        f.write(text)


def penalty(rows):
    lines = ["Penalty cycle group generation rank distance high fitness"]
    lines += ["Penalty 0 0 %d %d 1.5 0.1 %s" % (gen, rank, fit) for gen, rank, fit in rows]
    return "\n".join(lines) + "\n"


class RootCase(unittest.TestCase):
    """A test with its own data root in a temporary directory."""

    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="gp-test-")
        self.root = os.path.join(self.tmp, "root")
        os.mkdir(self.root)
        self.env = dict(os.environ, GP_DATA_ROOT=self.root)
        self.env.pop("PAGER", None)

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def path(self, address, *rest):
        """The path of an address; a field after the eighth names a file."""
        fields = address.split(":")
        if len(fields) > 3 and "." in fields[3]:
            fields[3:4] = fields[3].split(".", 1)
        return os.path.join(self.root, *fields, *rest)

    def make(self, address, files=None):
        """Make the directory of an address, with {name: text} files in it."""
        folder = self.path(address)
        os.makedirs(folder, exist_ok=True)
        for name, text in (files or {}).items():
            write(os.path.join(folder, name), text)
        return folder

    def tool(self, name, *args, stdin=None, env=None):
        """Run a tool; returns (exit status, stdout, stderr)."""
        result = subprocess.run([sys.executable, os.path.join(BIN, name)] + list(args),
                                input=stdin if stdin is not None else "",
                                stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                env=env or self.env, universal_newlines=True, timeout=60)
        return result.returncode, result.stdout, result.stderr

    def make_batch(self, batch=BATCH):
        """A batch as the evolution drivers leave it: run-001 done, run-002 going."""
        data = batch + ":data"
        self.make(data + ":config:text", {
            "run.cfg": "# test batch\npopulation 10\ngenerations 50\n",
            "description.txt": "biped walking, push tests from four sides\n",
            "started.txt": "Tue Mar 14 09:26:53 2006\n",
            "version.txt": "0.1.0\n",
            "seeds.txt": "run-001 11\nrun-002 12\n"})
        self.make(data + ":statistics:text", {"summary.txt": "run-001 4.31\n"})
        self.make(batch + ":run-001:syntax:text", dict(
            [("gen-%03d.sx" % g, "(ind (id g%d.i1) (gen %d) (fitness 1))\n" % (g, g))
             for g in range(1, 51)] + [("final.sx", "(ind (id g50.i1))\n")]))
        self.make(batch + ":run-001:statistics:text", {
            "penalty.txt": penalty([(1, 0, "1.25"), (50, 0, "4.31"), (49, 1, "3.5")])})
        self.make(batch + ":run-001:raw:text", {"log.txt": "generation 50 done\n"})
        self.make(batch + ":run-002:syntax:text",
                  {"gen-%03d.sx" % g: "(ind)\n" for g in range(1, 13)})
        self.make(batch + ":run-002:statistics:text", {
            "penalty.txt": penalty([(12, 0, "2.75"), (12, 1, "2.5")]) + "Penalty 0 0 1"})
