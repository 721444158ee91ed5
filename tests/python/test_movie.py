"""Movies and glTF: ghost-render --movie/--gltf and pcp, checked with
ffprobe, a .glb reader here, and three.js's GLTFLoader in headless
Chromium."""

import base64
import json
import os
import shutil
import struct
import subprocess
import sys
import tempfile
import unittest

import browser
from gpfixture import BIN, TOP

WALKER = os.path.join(TOP, "share", "blends", "walker.sx")
WALKER_CFG = os.path.join(TOP, "share", "configs", "biped-walk.cfg")
STEPS = 100          # the walker's trace: 100 steps of 0.01 s


def probe(path):
    out = subprocess.run(["ffprobe", "-v", "error", "-count_frames", "-select_streams", "v:0",
                          "-show_entries", "stream=nb_read_frames,codec_name:format=duration",
                          "-of", "json", path], stdout=subprocess.PIPE, check=True,
                         universal_newlines=True).stdout
    data = json.loads(out)
    stream = data["streams"][0]
    return int(stream["nb_read_frames"]), float(data["format"]["duration"]), stream["codec_name"]


def read_glb(path):
    with open(path, "rb") as f:
        data = f.read()
    magic, version, length = struct.unpack("<4sII", data[:12])
    json_length, json_type = struct.unpack("<I4s", data[12:20])
    doc = json.loads(data[20:20 + json_length].decode("utf-8"))
    at = 20 + json_length
    bin_length, bin_type = struct.unpack("<I4s", data[at:at + 8])
    return {"magic": magic, "version": version, "length": length, "size": len(data),
            "json_type": json_type, "bin_type": bin_type, "bin_length": bin_length, "doc": doc,
            "bin": data[at + 8:at + 8 + bin_length]}


class MovieCase(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="gp-movie-test-")
        cls.root = os.path.join(cls.tmp, "root")
        os.mkdir(cls.root)
        cls.env = dict(os.environ, GP_DATA_ROOT=cls.root)
        cls.movie = {}
        for ext in ("mp4", "gif", "webm"):
            cls.movie[ext] = os.path.join(cls.tmp, "walker." + ext)
        cls.glb = os.path.join(cls.tmp, "walker.glb")
        cls.render(["--size", "128x72", "--movie", cls.movie["mp4"], "--gltf", cls.glb])
        for ext in ("gif", "webm"):
            cls.render(["--size", "96x54", "--movie", cls.movie[ext]])

    @classmethod
    def render(cls, args):
        r = subprocess.run([os.path.join(BIN, "ghost-render"), "-c", WALKER_CFG, "--force", "--maxSteps=%d" % STEPS]
                           + args + [WALKER], env=cls.env, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                           universal_newlines=True, timeout=300)
        if r.returncode != 0:
            raise AssertionError(r.stderr)
        return r

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)


class TestMovie(MovieCase):
    def test_mp4_frames_and_duration(self):
        frames, duration, codec = probe(self.movie["mp4"])
        self.assertEqual(codec, "h264")
        self.assertEqual(frames, STEPS // 4)            # real time at 25 frames a second
        self.assertAlmostEqual(duration, STEPS * 0.01, delta=0.05)

    def test_gif_and_webm(self):
        for ext, codec in (("gif", "gif"), ("webm", "vp9")):
            frames, duration, got = probe(self.movie[ext])
            self.assertEqual(got, codec)
            self.assertEqual(frames, STEPS // 4, ext)
            self.assertAlmostEqual(duration, STEPS * 0.01, delta=0.1)

    def test_frames_are_labelled(self):
        # The label's dark text sits in the top-left corner of every frame.
        shot = os.path.join(self.tmp, "frame.png")
        subprocess.run(["ffmpeg", "-v", "error", "-y", "-i", self.movie["mp4"], "-vframes", "1", shot], check=True)
        corner = browser.grey(shot, (0, 0, 150, 12), 1)
        self.assertLess(min(corner), 80)

    def test_bad_movie_name(self):
        r = subprocess.run([os.path.join(BIN, "ghost-render"), "-c", WALKER_CFG, "--maxSteps=10",
                            "--movie", os.path.join(self.tmp, "x.avi"), WALKER],
                           stdout=subprocess.PIPE, stderr=subprocess.PIPE, universal_newlines=True)
        self.assertEqual(r.returncode, 1)
        self.assertIn(".mp4, .webm or .gif", r.stderr)
        self.assertFalse(os.path.exists(os.path.join(self.tmp, "x.avi")))

    def test_pcp_frames_to_gif_and_mp4(self):
        vis = "lab:dev:visualisation:biped-walk.shipped:walker"
        self.render(["--size", "64x36", "--every", "10", "--frames", vis + ":frames:png"])
        for ext, codec in (("gif", "gif"), ("mp4", "h264")):
            r = subprocess.run([sys.executable, os.path.join(BIN, "pcp"), vis + ":frames:png",
                                vis + ":frames:" + ext], env=self.env, stderr=subprocess.PIPE,
                               universal_newlines=True)
            self.assertEqual(r.returncode, 0, r.stderr)
            movie = os.path.join(self.root, "lab/dev/visualisation/biped-walk/shipped/walker/frames",
                                 ext, "walker-frames." + ext)
            frames, duration, got = probe(movie)
            self.assertEqual((frames, got), (STEPS // 10, codec))


class TestGltf(MovieCase):
    def test_glb_parses(self):
        g = read_glb(self.glb)
        self.assertEqual((g["magic"], g["version"]), (b"glTF", 2))
        self.assertEqual(g["length"], g["size"])
        self.assertEqual((g["json_type"], g["bin_type"]), (b"JSON", b"BIN\0"))
        doc = g["doc"]
        self.assertEqual(doc["asset"]["version"], "2.0")
        bodies = len(doc["nodes"])
        self.assertEqual(bodies, 7)                     # pelvis, thighs, shins, feet
        frames = STEPS
        channels = doc["animations"][0]["channels"]
        samplers = doc["animations"][0]["samplers"]
        self.assertEqual(len(channels), 2 * bodies)
        counts = {"translation": 0, "rotation": 0}
        for c in channels:
            acc = doc["accessors"][samplers[c["sampler"]]["output"]]
            counts[c["target"]["path"]] += acc["count"]
            self.assertEqual(doc["accessors"][samplers[c["sampler"]]["input"]]["count"], frames)
        self.assertEqual(counts, {"translation": frames * bodies, "rotation": frames * bodies})
        for view in doc["bufferViews"]:
            self.assertLessEqual(view["byteOffset"] + view["byteLength"], g["bin_length"])
        # Times from 0 s at 0.01 s a step.
        times = doc["accessors"][samplers[0]["input"]]
        self.assertAlmostEqual(times["max"][0], (frames - 1) * 0.01, places=5)

    def test_pcp_geometry_to_glb(self):
        vis = "lab:dev:visualisation:biped-walk.shipped:walker"
        self.render(["--every", "20", "--obj", vis + ":geometry:obj"])
        r = subprocess.run([sys.executable, os.path.join(BIN, "pcp"), vis + ":geometry:obj", vis + ":geometry:glb"],
                           env=self.env, stderr=subprocess.PIPE, universal_newlines=True)
        self.assertEqual(r.returncode, 0, r.stderr)
        g = read_glb(os.path.join(self.root, "lab/dev/visualisation/biped-walk/shipped/walker/geometry/glb",
                                  "walker-geometry.glb"))
        doc = g["doc"]
        self.assertEqual(len(doc["nodes"]), 7)
        for s in doc["animations"][0]["samplers"]:
            self.assertEqual(doc["accessors"][s["output"]]["count"], STEPS // 20)
        # The same first pose as ghost-render's own export.
        direct = read_glb(self.glb)["doc"]
        for a, b in zip(doc["nodes"], direct["nodes"]):
            self.assertEqual(a["name"], b["name"])
            for k in range(3):
                self.assertAlmostEqual(a["translation"][k], b["translation"][k], places=4)
                self.assertAlmostEqual(a["scale"][k], b["scale"][k], places=4)
            dot = sum(x * y for x, y in zip(a["rotation"], b["rotation"]))
            self.assertAlmostEqual(abs(dot), 1, places=4)

    def test_glb_loads_in_three(self):
        with open(self.glb, "rb") as f:
            data = base64.b64encode(f.read()).decode("ascii")
        page = os.path.join(self.tmp, "load.html")
        with open(page, "w") as f:
            f.write("""<!DOCTYPE html><html><body>
<script src="file:///usr/share/javascript/three/three.min.js"></script>
<script src="file:///usr/share/javascript/three/examples/js/loaders/GLTFLoader.js"></script>
<script>
var b = atob("%s"), bytes = new Uint8Array(b.length);
for (var i = 0; i < b.length; i++) bytes[i] = b.charCodeAt(i);
new THREE.GLTFLoader().parse(bytes.buffer, "", function (g) {
  var meshes = 0; g.scene.traverse(function (o) { if (o.isMesh) meshes++; });
  var clip = g.animations[0];
  document.body.setAttribute("data-loaded", meshes + " meshes " + clip.tracks.length + " tracks " +
    clip.duration.toFixed(2) + " s");
}, function (e) { document.body.setAttribute("data-loaded", "error " + e); });
</script></body></html>""" % data)
        dom = browser.chromium("file://" + page, dom=True, budget=1000)
        self.assertIn('data-loaded="7 meshes 14 tracks %.2f s"' % ((STEPS - 1) * 0.01), dom)


if __name__ == "__main__":
    unittest.main()
