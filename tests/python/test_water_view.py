"""gp-view shows water as ghost images do: a real run of the swimmer,
re-simulated by gp-sim --trace, drawn in headless Chromium on the water's
tint with its translucent surface; a character on land keeps the sky."""

import os
import subprocess
import sys
import unittest

import browser
import gpfixture
import gpview
from gpfixture import BIN, TOP

SWIM = "lab:dev:evolution:swimmer.batch-001:run-001"
SWIM_CFG = os.path.join(TOP, "share", "configs", "swimmer.cfg")
LAND = "lab:dev:evolution:biped-walk-servo.batch-001:run-001"
LAND_CFG = os.path.join(TOP, "share", "configs", "biped-walk-servo.cfg")


def count(path, test):
    width, height, data = browser.read_image(path)
    return sum(1 for i in range(0, width * height * 3, 3) if test(data[i], data[i + 1], data[i + 2]))


def tint(r, g, b):
    """The water's background tint, 176 206 222, give or take the fog's blend."""
    return abs(r - 176) <= 12 and abs(g - 206) <= 12 and abs(b - 222) <= 12


def sky(r, g, b):
    """The viewer's sky, 223 230 238."""
    return abs(r - 223) <= 4 and abs(g - 230) <= 4 and abs(b - 238) <= 4


class WaterView(gpfixture.RootCase):
    def evolve(self, cfg, run, steps):
        r = subprocess.run([os.path.join(BIN, "gp-evolve"), "-c", cfg, "-s", "1", "--population=6",
                            "--generations=1", "--maxSteps=%d" % steps, run], env=self.env,
                           stdout=subprocess.PIPE, stderr=subprocess.PIPE, universal_newlines=True, timeout=300)
        self.assertEqual(r.returncode, 0, r.stderr)

    def shot(self, run, name):
        page = os.path.join(self.tmp, name + ".html")
        r = subprocess.run([sys.executable, os.path.join(BIN, "gp-view"), "--export", page, run], env=self.env,
                           stdout=subprocess.PIPE, stderr=subprocess.PIPE, universal_newlines=True, timeout=300)
        self.assertEqual(r.returncode, 0, r.stderr)
        shot = os.path.join(self.tmp, name + ".png")
        dom = browser.chromium("file://" + page, size=(900, 600), screenshot=shot, dom=True, budget=2000)
        browser.assert_ready(self, dom)
        return shot

    def test_trace_names_the_surface(self):
        trace = os.path.join(self.tmp, "t.trace")
        r = subprocess.run([os.path.join(BIN, "gp-init"), "-c", SWIM_CFG, "-s", "1", "--population=1"],
                           stdout=subprocess.PIPE, check=True, universal_newlines=True)
        subprocess.run([os.path.join(BIN, "gp-sim"), "-c", SWIM_CFG, "--maxSteps=10", "--trace", trace],
                       input=r.stdout, stdout=subprocess.DEVNULL, check=True, universal_newlines=True)
        with open(trace) as f:
            motion = gpview.trace_to_motion(f.read())
        self.assertTrue(motion["water"])
        self.assertEqual(motion["surface"], 10)
        land = "(trace (id x) (character c) (dt 0.01) (main a) (bodies (a box 1 1 1)))\n(frame 0 (test 0) (a 0 0 0 1 0 0 0))\n"
        plain = gpview.trace_to_motion(land)
        self.assertFalse(plain["water"])
        self.assertIsNone(plain["surface"])
        whole = gpview.trace_to_motion(land.replace("(dt 0.01)", "(dt 0.01) (water infinite)"))
        self.assertTrue(whole["water"])
        self.assertIsNone(whole["surface"])

    def test_viewer_draws_the_water(self):
        self.evolve(SWIM_CFG, SWIM, 100)
        shot = self.shot(SWIM, "swim")
        self.assertGreater(count(shot, tint), 20000)
        # No sky behind the water: on land it fills more than 20000 pixels;
        # here a lit body's edge, at whatever frame the playing page shows,
        # may land a stray pixel or two within the sky's colour.
        self.assertLess(count(shot, sky), 100)
        # On land the same page keeps its sky and has no tint.
        self.evolve(LAND_CFG, LAND, 60)
        shot = self.shot(LAND, "land")
        self.assertGreater(count(shot, sky), 20000)
        self.assertLess(count(shot, tint), 500)


if __name__ == "__main__":
    unittest.main()
