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
        status, out, err = self.prm("-v", BATCH, BATCH + ":run-001")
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
        status, _, err = self.prm("ms:+")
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
        self.assertEqual(self.prm("--version")[:2], (0, "prm (gp toolkit) 0.1.0\n"))
