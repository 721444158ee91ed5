"""gp-view shows a motion capture clip's skeleton beside the character: a
real run on biped-mocap, re-simulated by gp-sim --trace, drawn in headless
Chromium, with the clip's bones in their own colour."""

import os
import subprocess
import sys
import unittest

import browser
import gpfixture
import gpview
from gpfixture import BIN, TOP

RUN = "lab:dev:evolution:biped-mocap.batch-001:run-001"
CFG = os.path.join(TOP, "share", "configs", "biped-mocap.cfg")


def clip_pixels(path):
    """Pixels of the clip's colour (0x2e9e6a under the viewer's lights):
    green above blue above red, unlike every colour of the body palette."""
    width, height, data = browser.read_image(path)
    n = 0
    for i in range(0, width * height * 3, 3):
        r, g, b = data[i], data[i + 1], data[i + 2]
        if g > b + 25 and b > r + 25:
            n += 1
    return n


class MocapView(gpfixture.RootCase):
    def evolve(self, cfg, run):
        r = subprocess.run([os.path.join(BIN, "gp-evolve"), "-c", cfg, "-s", "1", "--population=6",
                            "--generations=1", "--maxSteps=120", run], env=self.env,
                           stdout=subprocess.PIPE, stderr=subprocess.PIPE, universal_newlines=True, timeout=300)
        self.assertEqual(r.returncode, 0, r.stderr)

    def test_trace_names_the_clip_bones(self):
        trace = os.path.join(self.tmp, "t.trace")
        record = "(ind (id g1.i0) (gen 1) (ctl (hip.l.x (clip hip.l.x)) (hip.l.z 0) (knee.l (clip knee.l)) (ankle.l 0)))\n"
        subprocess.run([os.path.join(BIN, "gp-sim"), "-c", CFG, "--maxSteps=20", "--trace", trace],
                       input=record, stdout=subprocess.DEVNULL, check=True, universal_newlines=True)
        with open(trace) as f:
            motion = gpview.trace_to_motion(f.read())
        names = [s["name"] for s in motion["shapes"]]
        self.assertEqual(names[:7], ["pelvis", "thigh.l", "shin.l", "foot.l", "thigh.r", "shin.r", "foot.r"])
        self.assertIn("clip:LeftLeg", names)
        self.assertEqual(len([n for n in names if n.startswith("clip:")]), 8)
        self.assertEqual(len(motion["tests"][0]["poses"]), 20 * 7 * len(names))

    def test_viewer_draws_the_clip_beside_the_character(self):
        self.evolve(CFG, RUN)
        page = os.path.join(self.tmp, "page.html")
        r = subprocess.run([sys.executable, os.path.join(BIN, "gp-view"), "--export", page, RUN], env=self.env,
                           stdout=subprocess.PIPE, stderr=subprocess.PIPE, universal_newlines=True, timeout=300)
        self.assertEqual(r.returncode, 0, r.stderr)
        shot = os.path.join(self.tmp, "page.png")
        dom = browser.chromium("file://" + page, size=(900, 600), screenshot=shot, dom=True, budget=2000)
        browser.assert_ready(self, dom)
        self.assertGreater(clip_pixels(shot), 100)

        # The same body without a clip: none of that colour.
        plain = "lab:dev:evolution:biped-walk-servo.batch-001:run-001"
        self.evolve(os.path.join(TOP, "share", "configs", "biped-walk-servo.cfg"), plain)
        r = subprocess.run([sys.executable, os.path.join(BIN, "gp-view"), "--export", page, plain], env=self.env,
                           stdout=subprocess.PIPE, stderr=subprocess.PIPE, universal_newlines=True, timeout=300)
        self.assertEqual(r.returncode, 0, r.stderr)
        browser.chromium("file://" + page, size=(900, 600), screenshot=shot, budget=2000)
        self.assertLess(clip_pixels(shot), 20)


if __name__ == "__main__":
    unittest.main()
