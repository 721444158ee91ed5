"""prm: dry runs, questions, refusals."""

import os

import gpfixture

BATCH = "ms:dev:evolution:biped.batch-001"


class PrmTests(gpfixture.RootCase):
    def setUp(self):
        super().setUp()
        for run in ("run-001", "run-002", "data"):
            self.make(BATCH + ":%s:raw:text" % run, {"log.txt": run})

    def prm(self, *args, **kw):
        return self.tool("prm", *args, **kw)

    def exists(self, address):
        return os.path.isdir(self.path(address))

    def test_removes_matching_directories(self):
        status, out, err = self.prm("-v", BATCH + ":run-+")
        self.assertEqual((status, err), (0, ""))
        self.assertEqual(out.splitlines(), ["removed %s:run-001" % BATCH,
                                            "removed %s:run-002" % BATCH])
        self.assertFalse(self.exists(BATCH + ":run-001"))
        self.assertTrue(self.exists(BATCH + ":data"))

    def test_quiet_by_default(self):
        self.assertEqual(self.prm(BATCH + ":run-001"), (0, "", ""))
        self.assertFalse(self.exists(BATCH + ":run-001"))

    def test_dry_run_removes_nothing(self):
        status, out, _ = self.prm("-n", BATCH + ":+")
        self.assertEqual(status, 0)
        self.assertEqual(out.splitlines(), ["would remove %s:%s" % (BATCH, r)
                                            for r in ("data", "run-001", "run-002")])
        for run in ("data", "run-001", "run-002"):
            self.assertTrue(self.exists(BATCH + ":" + run))

    def test_interactive_removes_only_what_is_agreed(self):
        status, out, err = self.prm("-i", "-v", BATCH + ":+", stdin="n\ny\nno\n")
        self.assertEqual(status, 0)
        self.assertEqual(err.count("prm: remove "), 3)
        self.assertEqual(out, "removed %s:run-001\n" % BATCH)
        self.assertTrue(self.exists(BATCH + ":data"))
        self.assertFalse(self.exists(BATCH + ":run-001"))
        self.assertTrue(self.exists(BATCH + ":run-002"))

    def test_interactive_with_no_answer_keeps_everything(self):
        status, _, _ = self.prm("-i", BATCH, stdin="")
        self.assertEqual(status, 0)
        self.assertTrue(self.exists(BATCH))

    def test_nested_matches_removed_once(self):
        status, out, err = self.prm("-f", "-v", BATCH, BATCH + ":run-001")
        self.assertEqual((status, err), (0, ""))
        self.assertEqual(out, "removed %s\n" % BATCH)

    def test_address_matching_nothing_removes_nothing(self):
        status, out, err = self.prm(BATCH + ":run-001", BATCH + ":run-999")
        self.assertEqual((status, out), (1, ""))
        self.assertIn("no directory matches %s:run-999; nothing removed" % BATCH, err)
        self.assertTrue(self.exists(BATCH + ":run-001"))

    def test_bad_addresses_refused(self):
        for address in ("ms:..", "ms/dev", "", "a::b", "ms:dev:evolution:biped:batch-001"):
            status, _, err = self.prm(address)
            self.assertEqual(status, 2, address)
            self.assertTrue(err.startswith("prm: address"), err)
        self.assertTrue(self.exists(BATCH))
        status, _, err = self.prm()
        self.assertEqual(status, 2)

    def test_root_is_never_removed(self):
        os.symlink(self.root, self.path("ms:root"))
        status, _, err = self.prm("ms:root")
        self.assertEqual(status, 1)
        self.assertIn("refusing to remove the data root", err)
        self.assertTrue(self.exists(BATCH))

    def test_link_leading_outside_is_not_followed(self):
        outside = os.path.join(self.tmp, "outside")
        os.makedirs(os.path.join(outside, "keep"))
        os.symlink(outside, self.path("ms:ext"))
        status, _, err = self.prm("ms:ext")
        self.assertEqual(status, 1)
        self.assertIn("skipping ms:ext: symbolic link leads outside", err)
        status, _, err = self.prm("-f", "ms:+")
        self.assertEqual(status, 0)
        self.assertTrue(os.path.isdir(os.path.join(outside, "keep")))
        self.assertTrue(os.path.islink(self.path("ms:ext")))

    def test_link_inside_root_removed_as_a_link(self):
        os.symlink(self.path(BATCH), self.path("ms:dev:evolution:walker"))
        status, _, err = self.prm("ms:dev:evolution:walker")
        self.assertEqual((status, err), (0, ""))
        self.assertFalse(os.path.lexists(self.path("ms:dev:evolution:walker")))
        self.assertTrue(self.exists(BATCH + ":run-001:raw:text"))

    def test_version(self):
        self.assertEqual(self.prm("--version")[:2], (0, "prm (gp toolkit) %s\n" % gpfixture.VERSION))

    def test_whole_batches_are_asked_about(self):
        status, out, err = self.prm(BATCH, stdin="n\n")
        self.assertEqual((status, out), (1, ""))
        self.assertIn("prm: remove 1 directory holding whole batches (%s)? " % BATCH, err)
        self.assertIn("prm: nothing removed (-f removes without asking)", err)
        self.assertTrue(self.exists(BATCH + ":run-001"))
        status, _, err = self.prm("ms:+", stdin="")
        self.assertEqual(status, 1)
        self.assertTrue(self.exists(BATCH))
        self.assertEqual(self.prm("ms:+", stdin="y\n")[0], 0)
        self.assertFalse(self.exists("ms:dev"))

    def test_whole_root_asked_about_and_forced(self):
        self.make("other:dev:evolution:quartic.batch-001:run-001")
        status, _, err = self.prm("+", stdin="")
        self.assertEqual(status, 1)
        self.assertIn("remove 2 directories holding whole batches (ms, other)", err)
        self.assertTrue(self.exists(BATCH) and self.exists("other:dev"))
        self.assertEqual(self.prm("-f", "+"), (0, "", ""))
        self.assertEqual(os.listdir(self.root), [])

    def test_below_a_batch_nothing_is_asked(self):
        self.assertEqual(self.prm(BATCH + ":+"), (0, "", ""))
        self.assertTrue(self.exists(BATCH))

    def test_closed_stdin_answers_no_in_one_line(self):
        import subprocess
        import sys
        for args in (["-i", BATCH + ":run-001"], [BATCH]):
            result = subprocess.run([sys.executable, os.path.join(gpfixture.BIN, "prm")] + args,
                                    stdin=subprocess.DEVNULL, stdout=subprocess.PIPE,
                                    stderr=subprocess.PIPE, env=self.env, universal_newlines=True,
                                    timeout=60, preexec_fn=lambda: os.close(0))
            self.assertNotIn("Traceback", result.stderr, args)
            self.assertEqual(len(result.stderr.splitlines()), 1 if args[0] == "-i" else 2, result.stderr)
            self.assertTrue(self.exists(BATCH + ":run-001"))

    def test_stored_binaries_go_with_the_last_batch_that_links_them(self):
        store = os.path.join(self.root, ".binaries")
        os.makedirs(store)
        shared, own = os.path.join(store, "a" * 64), os.path.join(store, "b" * 64)
        for path in (shared, own):
            gpfixture.write(path, path)
        other = "ms:dev:evolution:biped.batch-002"
        for batch, names in ((BATCH, (shared, own)), (other, (shared,))):
            folder = self.make(batch + ":data:program:binary")
            for i, name in enumerate(names):
                os.link(name, os.path.join(folder, "tool%d" % i))
        self.assertEqual(self.prm("-f", BATCH)[0], 0)
        self.assertTrue(os.path.exists(shared))
        self.assertFalse(os.path.exists(own))
        self.assertEqual(self.prm("-f", other)[0], 0)
        self.assertEqual(sorted(os.listdir(store)), ["lock"])
