"""gp-tui driven for real inside a detached tmux session."""

import os
import shlex
import shutil
import subprocess
import sys
import time
import unittest

import gpfixture

BATCH = gpfixture.BATCH


@unittest.skipUnless(shutil.which("tmux"), "tmux missing")
class TuiTests(gpfixture.RootCase):
    def setUp(self):
        super().setUp()
        self.make_batch()
        self.socket = "gp-tui-test-%d-%d" % (os.getpid(), id(self))
        self.errors = os.path.join(self.tmp, "tui.err")
        self.started = False

    def tearDown(self):
        if self.started:
            subprocess.run(["tmux", "-L", self.socket, "kill-server"],
                           stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        super().tearDown()

    def tmux(self, *args):
        return subprocess.run(["tmux", "-L", self.socket, "-f", os.devnull] + list(args),
                              stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                              universal_newlines=True, timeout=10)

    def start(self, *args):
        self.start_with_env("PAGER=", *args)

    def start_with_env(self, assignments, *args):
        command = "env GP_DATA_ROOT=%s %s %s %s %s 2>%s" % (
            shlex.quote(self.root), assignments, shlex.quote(sys.executable),
            shlex.quote(os.path.join(gpfixture.BIN, "gp-tui")),
            " ".join(shlex.quote(a) for a in args), shlex.quote(self.errors))
        result = self.tmux("new-session", "-d", "-x", "120", "-y", "40", command)
        self.assertEqual(result.returncode, 0, result.stderr)
        self.started = True

    def screen(self):
        return self.tmux("capture-pane", "-p").stdout

    def wait_for(self, text, timeout=8):
        deadline = time.time() + timeout
        while time.time() < deadline:
            shown = self.screen()
            if text in shown:
                return shown
            time.sleep(0.05)
        errors = open(self.errors).read() if os.path.exists(self.errors) else ""
        self.fail("%r never shown; screen:\n%s\nstderr:\n%s" % (text, self.screen(), errors))

    def keys(self, *keys):
        self.tmux("send-keys", *keys)

    def running(self):
        return self.tmux("has-session").returncode == 0

    def test_browse_to_batch_summary_refresh_and_files(self):
        self.start()
        self.wait_for("motionSynthesis:development:evolution:biped")
        self.keys("Enter")
        self.wait_for("batch-001")
        self.wait_for("started Tue Mar 14 09:26:53 2006")
        self.keys("Enter")
        shown = self.wait_for("run-002")
        self.assertIn("description: biped walking, push tests from four sides", shown)
        self.assertIn("started:     Tue Mar 14 09:26:53 2006", shown)
        self.assertIn("generations: 50", shown)
        self.assertIn("runs:        2, 1 finished, best fitness 4.31", shown)
        self.assertRegex(shown, r"run-001 +gen 50/50  best 4\.31")
        self.assertRegex(shown, r"run-002 +gen 12/50  best 2\.75")

        # The run goes on; "s" shows its new state.
        run2 = BATCH + ":run-002"
        gpfixture.write(self.path(run2 + ":syntax:text:gen-013.sx"), "(ind)\n")
        with open(self.path(run2 + ":statistics:text:penalty.txt"), "a") as f:
            f.write("3 1 1.5 0.1 1.0\nPenalty 0 0 13 0 1.5 0.1 3.125\nPenalty 0 0 13 1 9")
        self.keys("s")
        self.wait_for("gen 13/50  best 3.125")

        # Open run-002, then its penalty table in the built-in pager.
        self.keys("j", "Enter")
        shown = self.wait_for("statistics:text/penalty.txt")
        self.assertIn("syntax:text/gen-013.sx", shown)
        self.keys("Enter")
        shown = self.wait_for("Penalty cycle group generation rank distance high fitness")
        self.assertIn("Penalty 0 0 13 0 1.5 0.1 3.125", shown)
        self.keys("q")
        self.wait_for("syntax:text/gen-001.sx")
        self.keys("h")
        self.wait_for("run-001")
        self.keys("q")
        deadline = time.time() + 5
        while self.running() and time.time() < deadline:
            time.sleep(0.05)
        self.assertFalse(self.running(), "q did not quit")

    def test_refreshes_by_itself_and_shows_planned_runs(self):
        # Three runs planned, two started: the third is listed as waiting.
        gpfixture.write(self.path(BATCH + ":data:config:text:seeds.txt"), "11\n12\n13\n")
        self.start("--refresh", "0.5", BATCH)
        shown = self.wait_for("run-003")
        self.assertRegex(shown, r"run-003 +not started")
        self.assertIn("runs:        2 of 3 planned, 1 finished", shown)
        self.assertRegex(shown, r"run-002 +gen 12/50  best 2\.75")
        # A new generation of run-002 appears with no key pressed.
        run2 = BATCH + ":run-002"
        gpfixture.write(self.path(run2 + ":syntax:text:gen-013.sx"), "(ind)\n")
        with open(self.path(run2 + ":statistics:text:penalty.txt"), "a") as f:
            f.write("\nPenalty 0 0 13 0 1.5 0.1 3.125\n")
        self.wait_for("gen 13/50  best 3.125")
        # A run that reached its stopFitness counts as finished.
        gpfixture.write(self.path(run2 + ":raw:text:complete.txt"), "stopped after generation 13 of 50\n")
        shown = self.wait_for("complete (stopFitness reached)")
        self.wait_for("2 of 3 planned, 2 finished")

    def test_start_at_a_batch_address(self):
        self.start(BATCH)
        shown = self.wait_for("run-001")
        self.assertIn("gp-tui  " + BATCH, shown)
        self.assertIn("generations: 50", shown)
        self.keys("G", "Enter")      # the data run is the last line
        self.wait_for("config:text/description.txt")
        self.keys("h", "h")
        self.wait_for("batch-001")

    def test_files_open_with_pager_when_set(self):
        seen = os.path.join(self.tmp, "paged")
        pager = "sh -c 'cp \"$1\" %s' pager" % seen
        command_env = "PAGER=" + shlex.quote(pager)
        self.start_with_env(command_env, BATCH + ":run-001")
        self.wait_for("raw:text/log.txt")
        self.keys("Enter")        # the first file is raw:text/log.txt
        deadline = time.time() + 5
        while not os.path.exists(seen) and time.time() < deadline:
            time.sleep(0.05)
        with open(seen) as f:
            self.assertEqual(f.read(), "generation 50 done\n")
        self.wait_for("raw:text/log.txt")   # back in the list afterwards

    def test_bad_address_is_refused_before_the_screen(self):
        status, _, err = self.tool("gp-tui", BATCH + ":run+")
        self.assertEqual(status, 2)
        self.assertIn("level 6 (run) has the wildcard", err)
        status, _, err = self.tool("gp-tui", "ms:dev:evolution:biped.batch-009")
        self.assertEqual(status, 1)
        self.assertIn("no directory matches", err)
        self.assertEqual(self.tool("gp-tui", "--version")[:2], (0, "gp-tui (gp toolkit) %s\n" % gpfixture.VERSION))


class ProgressTests(gpfixture.RootCase):
    """The progress rules, without a terminal."""

    def test_progress_from_generation_files_and_penalty(self):
        import gprun
        self.make_batch()
        batch = gprun.Batch(self.root, tuple(BATCH.replace(".", ":").split(":")))
        self.assertEqual(batch.total, 50)
        self.assertEqual(batch.runs, [("run-001", 50, 50, 4.31), ("run-002", 12, 50, 2.75)])
        # Without gen files the highest generation of penalty.txt counts.
        folder = self.path(BATCH + ":run-003:statistics:text")
        gpfixture.write(os.path.join(folder, "penalty.txt"),
                        gpfixture.penalty([(7, 0, "-1.5"), (8, 0, "-2")]))
        self.assertEqual(gprun.run_progress(self.path(BATCH + ":run-003")), (8, -1.5))
        self.assertEqual(gprun.run_progress(self.path(BATCH + ":run-404")), (None, None))
        # Lines cut short by a writer, or still being written, never count.
        gpfixture.write(os.path.join(folder, "penalty.txt"),
                        gpfixture.penalty([(7, 0, "1")]) + "Penalty 0 0 9 0 1.5\n"
                        "Penalty 0 0 8 0 1.5 0.1 2\nPenalty 0 0 9 0 1.5 0.1 77")
        self.assertEqual(gprun.penalty_progress(os.path.join(folder, "penalty.txt")), (8, 2.0))
