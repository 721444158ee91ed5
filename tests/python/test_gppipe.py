"""The address module itself: grammar, formatting, paths, sizes."""

import os
import subprocess
import unittest

import gpfixture
import gppipe


class ParseTests(unittest.TestCase):
    def test_full_address_has_eight_levels(self):
        levels = gppipe.parse("motionSynthesis:development:evolution:biped.batch-001:"
                              "run-003:syntax:text")
        self.assertEqual(levels, ("motionSynthesis", "development", "evolution", "biped",
                                  "batch-001", "run-003", "syntax", "text"))

    def test_shorter_address_names_shallower_level(self):
        self.assertEqual(gppipe.parse("motionSynthesis:development"),
                         ("motionSynthesis", "development"))
        self.assertEqual(len(gppipe.parse("a:b:c:d")), 4)
        self.assertEqual(len(gppipe.parse("a:b:c:d.e")), 5)

    def test_format_round_trips(self):
        for text in ("a", "a:b:c", "a:b:c:d", "a:b:c:d.e", "a:b:c:d.e:f:g:h",
                     "+:+:visualisation:+.+:+:+:+obj"):
            self.assertEqual(gppipe.format_address(gppipe.parse(text)), text)

    def assertRefused(self, text, *words, patterns=True):
        with self.assertRaises(gppipe.AddressError) as caught:
            gppipe.parse(text, patterns)
        message = str(caught.exception)
        self.assertIn('address "%s"' % text, message)
        for word in words:
            self.assertIn(word, message)

    def test_empty_level_is_named(self):
        self.assertRefused("a::b", "level 2 (sequence) is empty")
        self.assertRefused(":a", "level 1 (job) is empty")
        self.assertRefused("a:b:c:d.", "level 5 (batch) is empty")
        self.assertRefused("a:b:c:.e", "level 4 (character) is empty")
        self.assertRefused("a:b:", "level 3 (category) is empty")
        self.assertRefused("", "empty")

    def test_slash_and_dotdot_refused(self):
        self.assertRefused("a/b", "level 1 (job)", '"/"')
        self.assertRefused("a:..:b", "level 2 (sequence)", '".."')
        self.assertRefused("a:b:c:..", "level 4 (character)", '".."')
        self.assertRefused("..", "level 1 (job)")

    def test_dot_in_wrong_place(self):
        self.assertRefused("a.b", "level 1 (job)", '"."')
        self.assertRefused("a:b:c:d.e:f.g", "level 6 (run)", '"."')
        self.assertRefused("a:b:c:d.e.f", "level 5 (batch)", '"."')

    def test_batch_needs_dot_not_colon(self):
        self.assertRefused("a:b:c:biped:run-001", "level 5 (batch) is missing", '"."')

    def test_more_than_eight_levels(self):
        self.assertRefused("a:b:c:d.e:f:g:h:i", "9 levels", "at most 8")

    def test_bad_characters(self):
        self.assertRefused("a:b c", "level 2 (sequence)", 'bad character " "')
        self.assertRefused("a:b*", 'bad character "*"')
        self.assertRefused("a:bé", 'bad character "é"')

    def test_wildcard_refused_where_one_directory_is_needed(self):
        self.assertRefused("a:b+", "level 2 (sequence)", "wildcard", patterns=False)
        self.assertEqual(gppipe.parse("a:b", patterns=False), ("a", "b"))


class RootTests(gpfixture.RootCase):
    def test_default_root_is_home_gp_data(self):
        self.assertEqual(gppipe.data_root({"HOME": "/home/u"}), "/home/u/gp-data")
        self.assertEqual(gppipe.data_root({"HOME": "/home/u", "GP_DATA_ROOT": ""}),
                         "/home/u/gp-data")
        self.assertEqual(gppipe.data_root({"GP_DATA_ROOT": "/data/gp"}), "/data/gp")

    def test_match_wildcards_sorted(self):
        for c in ("bipedbalance", "biped", "creature"):
            self.make("j:s:evolution:%s.batch-001" % c)
        found = gppipe.match(self.root, gppipe.parse("j:s:evolution:biped+"))
        self.assertEqual([f[3] for f in found], ["biped", "bipedbalance"])
        self.assertEqual(len(gppipe.match(self.root, ("+", "+", "+", "+", "+"))), 3)

    def test_paths_and_addresses_convert(self):
        folder = self.make("j:s:evolution:biped.batch-001:run-001:syntax:text")
        levels = gppipe.parse("j:s:evolution:biped.batch-001:run-001:syntax:text")
        self.assertEqual(gppipe.to_path(self.root, levels), folder)
        self.assertEqual(gppipe.from_path(self.root, folder), levels)
        self.assertEqual(gppipe.from_path(self.root, self.root), ())
        with self.assertRaises(gppipe.RootError):
            gppipe.from_path(self.root, self.tmp)
        with self.assertRaises(gppipe.AddressError):
            gppipe.to_path(self.root, ("j", "s+"))

    def test_complete_level_by_level(self):
        self.make("j:s:evolution:biped.batch-001:run-001:syntax:text")
        self.make("j:s:evolution:bipedbalance.batch-002")
        self.make("j:t")
        self.assertEqual(gppipe.complete(self.root, ""), ["j:"])
        self.assertEqual(gppipe.complete(self.root, "j:"), ["j:s:", "j:t:"])
        self.assertEqual(gppipe.complete(self.root, "j:s:evolution:bi"),
                         ["j:s:evolution:biped.", "j:s:evolution:bipedbalance."])
        self.assertEqual(gppipe.complete(self.root, "j:s:evolution:+."),
                         ["j:s:evolution:+.batch-001:", "j:s:evolution:+.batch-002:"])
        self.assertEqual(gppipe.complete(self.root,
                                         "j:s:evolution:biped.batch-001:run-001:syntax:"),
                         ["j:s:evolution:biped.batch-001:run-001:syntax:text"])
        self.assertEqual(gppipe.complete(self.root, "j:..:"), [])

    def test_confine_follows_links_that_stay_inside(self):
        real = os.path.realpath(self.root)
        self.make("j:s:evolution:biped.batch-001")
        os.symlink(os.path.join(self.root, "j", "s"), os.path.join(self.root, "j", "t"))
        self.assertEqual(gppipe.confine(self.root, "j/t/evolution"),
                         os.path.join(real, "j", "s", "evolution"))
        self.assertEqual(gppipe.confine(self.root, "j/s/new/not-yet"),
                         os.path.join(real, "j", "s", "new", "not-yet"))
        self.assertEqual(gppipe.confine(self.root, self.root), real)

    def test_confine_refuses_a_link_leading_out(self):
        self.make("j:s:evolution")
        outside = os.path.join(self.tmp, "elsewhere")
        os.mkdir(outside)
        link = os.path.join(self.root, "j", "s", "evolution", "biped")
        os.symlink(outside, link)
        with self.assertRaises(gppipe.AddressError) as caught:
            gppipe.confine(self.root, os.path.join(link, "batch-001"))
        message = str(caught.exception)
        self.assertIn('address "j:s:evolution:biped.batch-001"', message)
        self.assertIn("symbolic link %s leads outside the data root" % link, message)
        with self.assertRaises(gppipe.AddressError):
            gppipe.confine(self.root, self.tmp)


HERE = os.path.dirname(os.path.abspath(__file__))
TOP = os.path.normpath(os.path.join(HERE, "..", ".."))


class SharedTableTests(unittest.TestCase):
    """tests/fixtures/addresses.txt: the answers C++, Python and sh share."""

    def test_every_address_in_the_table(self):
        rows = 0
        with open(os.path.join(TOP, "tests", "fixtures", "addresses.txt"), encoding="utf-8") as f:
            for line in f:
                line = line.rstrip("\n")
                if not line or line.startswith("#"):
                    continue
                text, want = line.split("\t", 1)
                try:
                    got = "/".join(gppipe.parse(text, patterns=False))
                except gppipe.AddressError as e:
                    prefix = 'address "%s": ' % text
                    self.assertTrue(str(e).startswith(prefix), str(e))
                    got = "error: " + str(e)[len(prefix):]
                self.assertEqual(got, want, text)
                rows += 1
        self.assertGreater(rows, 20)

    def test_run_layout_is_the_one_gp_address_prints(self):
        tool = os.path.join(TOP, "bin", "gp-address")
        if not os.access(tool, os.X_OK):
            self.skipTest("bin/gp-address not built")
        out = subprocess.run([tool, "--layout"], stdout=subprocess.PIPE, check=True,
                             universal_newlines=True).stdout
        self.assertEqual([tuple(l.split(" ", 1)) for l in out.splitlines()],
                         list(gppipe.RUN_LAYOUT))

    def test_generation_files_by_digits_only(self):
        self.assertEqual(gppipe.generation_of("gen-007.sx"), 7)
        for other in ("gen-.sx", "gen-x1.sx", "gen-+5.sx", "gen-\u0665.sx", "gen-5.sx~"):
            self.assertEqual(gppipe.generation_of(other), 0, other)
        self.assertEqual(gppipe.run_file("/r", "population"), "/r/syntax/text/population.sx")


class SizeTests(unittest.TestCase):
    def test_human_size_like_du(self):
        self.assertEqual(gppipe.human_size(0), "0")
        self.assertEqual(gppipe.human_size(1023), "1023")
        self.assertEqual(gppipe.human_size(1024), "1.0K")
        self.assertEqual(gppipe.human_size(1500), "1.5K")     # rounded up
        self.assertEqual(gppipe.human_size(10 * 1024 - 1), "10K")
        self.assertEqual(gppipe.human_size(3 * 1024 * 1024), "3.0M")
        self.assertEqual(gppipe.human_size(200 * 1024 * 1024 + 1), "201M")
        self.assertEqual(gppipe.human_size(5 * 1024 ** 3), "5.0G")


if __name__ == "__main__":
    unittest.main()
