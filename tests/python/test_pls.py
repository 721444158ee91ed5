"""pls run for real against a data root made for each test."""

import os

import gpfixture


class PlsTests(gpfixture.RootCase):
    def setUp(self):
        super().setUp()
        self.make("ms:dev:evolution:biped.batch-001:run-001:syntax:text",
                  {"gen-001.sx": "(ind)\n"})
        self.make("ms:dev:evolution:bipedbalance.batch-001:data:config:text",
                  {"run.cfg": "generations 5\n"})
        self.make("ms:dev:visualisation:biped.batch-001:run-001:geometry:obj",
                  {"a.obj": "v 0 0 0\n"})
        self.make("ms:dev:visualisation:biped.batch-001:run-001:geometry:tiffobj")
        self.make("ms:dev:visualisation:creature.batch-002:run-001:ghost:png")

    def pls(self, *args, **kw):
        return self.tool("pls", *args, **kw)

    def test_no_address_lists_every_directory_sorted(self):
        status, out, err = self.pls()
        self.assertEqual(status, 0, err)
        lines = out.splitlines()
        self.assertEqual(lines[0], "ms")
        self.assertIn("ms:dev:evolution:biped.batch-001", lines)
        self.assertIn("ms:dev:evolution:biped.batch-001:run-001:syntax:text", lines)
        self.assertIn("ms:dev:evolution:biped", lines)
        self.assertEqual(len(lines), len(set(lines)))
        # Tree order: every directory comes after the one it is in.
        for n, line in enumerate(lines):
            parent = line.rsplit(":", 1)[0] if ":" in line else None
            if parent and "." not in line.rsplit(":", 1)[1]:
                self.assertIn(parent, lines[:n])
        # ms, dev, 2 categories, 5 + 5 below evolution, 6 + 5 below visualisation.
        self.assertEqual(len(lines), 25)

    def test_wildcard_inside_one_level(self):
        status, out, _ = self.pls("ms:dev:evolution:biped+")
        self.assertEqual(out.splitlines(), ["ms:dev:evolution:biped",
                                            "ms:dev:evolution:bipedbalance"])
        _, out, _ = self.pls("ms:+:visualisation:+.+:+:+:+obj")
        self.assertEqual(out.splitlines(), [
            "ms:dev:visualisation:biped.batch-001:run-001:geometry:obj",
            "ms:dev:visualisation:biped.batch-001:run-001:geometry:tiffobj"])
        _, out, _ = self.pls("ms:dev:+")
        self.assertEqual(out.splitlines(), ["ms:dev:evolution", "ms:dev:visualisation"])
        _, out, _ = self.pls("ms:dev:+:+.batch-002")
        self.assertEqual(out.splitlines(), ["ms:dev:visualisation:creature.batch-002"])

    def test_exact_address_and_several_addresses(self):
        status, out, _ = self.pls("ms:dev", "ms:dev:evolution", "ms:dev")
        self.assertEqual(status, 0)
        self.assertEqual(out.splitlines(), ["ms:dev", "ms:dev:evolution"])

    def test_nothing_matches_exits_1(self):
        status, out, err = self.pls("ms:nothere")
        self.assertEqual((status, out), (1, ""))
        self.assertEqual(err, "pls: no directory matches ms:nothere\n")
        status, out, err = self.pls("ms:dev", "ms:nothere")
        self.assertEqual((status, out), (1, "ms:dev\n"))

    def test_full_paths(self):
        _, out, _ = self.pls("-p", "ms:dev:evolution:biped.batch-001")
        self.assertEqual(out, os.path.join(self.root, "ms/dev/evolution/biped/batch-001") + "\n")

    def test_files_listed_after_their_directory(self):
        _, out, _ = self.pls("-f", "ms:+:+:biped.+:run-001:+:+")
        self.assertEqual(out.splitlines(), [
            "ms:dev:evolution:biped.batch-001:run-001:syntax:text",
            "ms:dev:evolution:biped.batch-001:run-001:syntax:text/gen-001.sx",
            "ms:dev:visualisation:biped.batch-001:run-001:geometry:obj",
            "ms:dev:visualisation:biped.batch-001:run-001:geometry:obj/a.obj",
            "ms:dev:visualisation:biped.batch-001:run-001:geometry:tiffobj"])
        _, out, _ = self.pls("-p", "-f", "ms:dev:visualisation:biped.batch-001:run-001:geometry:obj")
        path = out.splitlines()[1]
        self.assertTrue(os.path.isfile(path), path)

    def test_sizes_and_empty_marks(self):
        png = self.path("ms:dev:visualisation:creature.batch-002:run-001:ghost:png")
        gpfixture.write(os.path.join(png, "a.png"), "x" * 1500)
        gpfixture.write(os.path.join(png, "b.png"), "y" * (3 * 1024 * 1024))
        status, out, _ = self.pls("-s", "-e", "ms:dev:visualisation:+.+:+:+:+")
        self.assertEqual(status, 0)
        self.assertEqual(out.splitlines(), [
            "8\tms:dev:visualisation:biped.batch-001:run-001:geometry:obj",
            "0\tms:dev:visualisation:biped.batch-001:run-001:geometry:tiffobj\tempty",
            "3.1M\tms:dev:visualisation:creature.batch-002:run-001:ghost:png"])
        _, out, _ = self.pls("-s", "-f", "ms:dev:visualisation:creature.batch-002:run-001:ghost:png")
        self.assertIn("1.5K\tms:dev:visualisation:creature.batch-002:run-001:ghost:png/a.png",
                      out.splitlines())
        # Emptiness looks at the whole tree below a directory.
        _, out, _ = self.pls("-e", "ms:dev:visualisation:+")
        self.assertEqual(out.splitlines(), ["ms:dev:visualisation:biped",
                                            "ms:dev:visualisation:creature"])
        self.make("ms:dev:visualisation:nothing.batch-001:run-001")
        _, out, _ = self.pls("-e", "ms:dev:visualisation:nothing")
        self.assertEqual(out, "ms:dev:visualisation:nothing\tempty\n")

    def test_bad_addresses_name_the_level(self):
        cases = {
            "a::b": 'pls: address "a::b": level 2 (sequence) is empty',
            "ms:dev/evolution": "level 2 (sequence) contains \"/\"",
            "ms:..": 'level 2 (sequence) is ".."',
            "ms:dev:evolution:biped.batch-001:run.1": 'level 6 (run) contains "."',
            "ms:dev:evolution:biped:batch-001": "level 5 (batch) is missing",
            "a:b:c:d.e:f:g:h:i": "at most 8",
            "ms:d$v": 'level 2 (sequence) has a bad character "$"',
            # A control character is shown, not sent to the terminal.
            "ms:d\x1b[2Jv": 'level 2 (sequence) has a bad character "\\x1b"',
        }
        for address, message in cases.items():
            status, out, err = self.pls(address)
            self.assertEqual(status, 2, address)
            self.assertEqual(out, "")
            self.assertIn(message, err)
            self.assertTrue(err.startswith("pls: "), err)
            self.assertNotIn("\x1b", err)

    def test_symlink_leading_outside_is_skipped_with_warning(self):
        outside = os.path.join(self.tmp, "outside")
        os.makedirs(os.path.join(outside, "secret"))
        os.symlink(outside, self.path("ms:escape"))
        os.symlink(os.path.join(outside, "secret"), self.path("ms:dev:evolution:bad"))
        status, out, err = self.pls()
        self.assertEqual(status, 0)
        self.assertNotIn("escape", out)
        self.assertNotIn("secret", out)
        self.assertNotIn("ms:dev:evolution:bad", out)
        self.assertIn("pls: warning: skipping ms:escape: symbolic link leads outside", err)
        status, out, err = self.pls("ms:escape")
        self.assertEqual((status, out), (1, ""))
        self.assertIn("warning: skipping ms:escape", err)
        status, out, err = self.pls("ms:escape:secret")
        self.assertEqual((status, out), (1, ""))
        _, out, _ = self.pls("ms:dev:evolution:+")
        self.assertNotIn("bad", out)

    def test_symlink_inside_root_is_followed(self):
        os.symlink(self.path("ms:dev"), self.path("ms:alias"))
        status, out, err = self.pls("ms:alias:evolution")
        self.assertEqual((status, out, err), (0, "ms:alias:evolution\n", ""))

    def test_hidden_and_unspellable_entries_ignored(self):
        os.makedirs(self.path("ms:dev") + "/.git")
        os.makedirs(self.path("ms:dev") + "/with space")
        _, out, _ = self.pls("ms:dev:+")
        self.assertEqual(out.splitlines(), ["ms:dev:evolution", "ms:dev:visualisation"])

    def test_missing_root(self):
        env = dict(self.env, GP_DATA_ROOT=os.path.join(self.tmp, "none"))
        status, out, err = self.pls(env=env)
        self.assertEqual(status, 1)
        self.assertIn("data root %s does not exist" % os.path.join(self.tmp, "none"), err)

    def test_default_root_is_home_gp_data(self):
        env = dict(self.env, HOME=self.tmp)
        del env["GP_DATA_ROOT"]
        os.makedirs(os.path.join(self.tmp, "gp-data", "homejob"))
        _, out, _ = self.pls(env=env)
        self.assertEqual(out, "homejob\n")

    def test_version_help_usage(self):
        self.assertEqual(self.pls("--version")[:2], (0, "pls (gp toolkit) %s\n" % gpfixture.VERSION))
        status, out, _ = self.pls("--help")
        self.assertEqual(status, 0)
        self.assertIn("-p", out)
        self.assertNotIn("--complete", out)
        status, _, err = self.pls("-x")
        self.assertEqual(status, 2)
        self.assertTrue(err.startswith("pls: "), err)

    def test_complete_option(self):
        _, out, _ = self.pls("--complete", "ms:dev:evolution:bi")
        self.assertEqual(out.splitlines(), ["ms:dev:evolution:biped.",
                                            "ms:dev:evolution:bipedbalance."])
        _, out, _ = self.pls("--complete", "ms:dev:v")
        self.assertEqual(out, "ms:dev:visualisation:\n")

    def test_names_printed_escaped(self):
        folder = self.path("ms:dev:evolution:biped.batch-001:run-001:syntax:text")
        for name in ("a\nms:forged", "b\x1b[2Jc", "back\\slash"):
            gpfixture.write(os.path.join(folder, name), "x\n")
        with open(os.path.join(os.fsencode(folder), b"bad\xffbyte"), "w") as f:
            f.write("x\n")
        status, out, err = self.pls("-f", "ms:dev:evolution:biped.batch-001:run-001:syntax:text")
        self.assertEqual((status, err), (0, ""))
        label = "ms:dev:evolution:biped.batch-001:run-001:syntax:text"
        self.assertEqual(out.splitlines(), [
            label, label + "/a\\x0ams:forged", label + "/b\\x1b[2Jc",
            label + "/back\\\\slash", label + "/bad\\xffbyte", label + "/gen-001.sx"])

    def test_full_device_is_one_line(self):
        import subprocess
        import sys
        with open("/dev/full", "w") as full:
            result = subprocess.run([sys.executable, os.path.join(gpfixture.BIN, "pls"), "-f"],
                                    stdout=full, stderr=subprocess.PIPE, env=self.env,
                                    universal_newlines=True, timeout=60)
        self.assertEqual(result.returncode, 1)
        self.assertEqual(result.stderr, "pls: write error: No space left on device\n")
