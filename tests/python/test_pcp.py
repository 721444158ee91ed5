"""pcp: copies, the "+" destination rule, overwriting, conversions."""

import os
import shutil
import stat
import subprocess
import unittest

import gpfixture

VIS = "ms:dev:visualisation:biped.batch-001"
OBJ = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1.5\nvn 0 0 1\nvt 0 0\ng body\n" \
      "f 1//1 2//1 3//1\nf 1/1/1 2/1/1 4/1/1 3/1/1\nf -4 -2 -1\n"


def read_ppm(path):
    """(width, height, [(r, g, b), ...]) of a binary 8-bit PPM."""
    with open(path, "rb") as f:
        data = f.read()
    fields, pos = [], 0
    while len(fields) < 4:
        while data[pos:pos + 1].isspace():
            pos += 1
        if data[pos:pos + 1] == b"#":
            pos = data.index(b"\n", pos)
            continue
        end = pos
        while not data[end:end + 1].isspace():
            end += 1
        fields.append(data[pos:end])
        pos = end
    pos += 1
    assert fields[0] == b"P6" and fields[3] == b"255", fields
    width, height = int(fields[1]), int(fields[2])
    pixels = data[pos:pos + 3 * width * height]
    return width, height, [tuple(pixels[i:i + 3]) for i in range(0, len(pixels), 3)]


class PcpTests(gpfixture.RootCase):
    def pcp(self, *args, **kw):
        return self.tool("pcp", *args, **kw)

    def test_copies_a_tree_to_a_plain_destination(self):
        self.make("ms:dev:evolution:biped.batch-001:run-001:syntax:text",
                  {"gen-001.sx": "(ind a)\n"})
        self.make("ms:dev:evolution:biped.batch-001:run-002:statistics:text")
        status, out, err = self.pcp("ms:dev:evolution:biped.batch-001",
                                    "ms:archive:evolution:biped.batch-007")
        self.assertEqual((status, out, err), (0, "", ""))
        copy = self.path("ms:archive:evolution:biped.batch-007:run-001:syntax:text:gen-001.sx")
        with open(copy) as f:
            self.assertEqual(f.read(), "(ind a)\n")
        self.assertTrue(os.path.isdir(self.path(
            "ms:archive:evolution:biped.batch-007:run-002:statistics:text")))

    def test_plus_in_destination_means_same_as_source(self):
        for c in ("biped", "creature"):
            self.make("ms:dev:evolution:%s.batch-001:data:config:text" % c,
                      {"run.cfg": "generations %d\n" % len(c)})
        self.make("ms:dev:evolution:other.batch-002:data:config:text", {"run.cfg": "x\n"})
        status, out, err = self.pcp("-v", "ms:dev:evolution:+.batch-001", "ms:keep:+:+.+")
        self.assertEqual(status, 0, err)
        for c in ("biped", "creature"):
            with open(self.path("ms:keep:evolution:%s.batch-001:data:config:text:run.cfg" % c)) as f:
                self.assertEqual(f.read(), "generations %d\n" % len(c))
        self.assertFalse(os.path.exists(self.path("ms:keep:evolution:other")))
        self.assertIn("copy %s %s" % (
            self.path("ms:dev:evolution:biped.batch-001:data:config:text:run.cfg"),
            self.path("ms:keep:evolution:biped.batch-001:data:config:text:run.cfg")),
            out.splitlines())

    def test_wildcard_source_into_plain_destination_merges(self):
        self.make(VIS + ":run-001:plot:png", {"fit-1.png": "a"})
        self.make(VIS + ":run-002:plot:png", {"fit-2.png": "b"})
        status, _, err = self.pcp(VIS + ":+:plot:png", VIS + ":all:plot:png")
        self.assertEqual(status, 0, err)
        self.assertEqual(sorted(os.listdir(self.path(VIS + ":all:plot:png"))),
                         ["fit-1.png", "fit-2.png"])

    def test_two_sources_for_one_file_are_refused(self):
        self.make(VIS + ":run-001:plot:png", {"fit.png": "a"})
        self.make(VIS + ":run-002:plot:png", {"fit.png": "b"})
        status, _, err = self.pcp(VIS + ":+:plot:png", VIS + ":all:plot:png")
        self.assertEqual(status, 1)
        self.assertIn("would both be copied to", err)
        self.assertFalse(os.path.exists(self.path(VIS + ":all")))

    def test_destination_patterns_and_levels_checked(self):
        self.make(VIS + ":run-001:plot:png", {"fit.png": "a"})
        status, _, err = self.pcp(VIS + ":+:plot:png", VIS + ":run+:plot:svg")
        self.assertEqual(status, 2)
        self.assertIn('level 6 (run) of DST must be a name or a lone "+"', err)
        status, _, err = self.pcp(VIS + ":run-001", VIS)
        self.assertEqual(status, 2)
        self.assertIn("SRC has 6 levels but DST has 5", err)
        status, _, err = self.pcp(VIS + ":run-001", VIS + ":run-001")
        self.assertEqual(status, 1)
        self.assertIn("same directory", err)
        status, _, err = self.pcp(VIS + ":none", VIS + ":other")
        self.assertEqual(status, 1)
        self.assertIn("no directory matches", err)
        status, _, err = self.pcp(VIS + ":run-001", VIS + ":..")
        self.assertEqual(status, 2)
        self.assertIn('level 6 (run) is ".."', err)

    def test_never_overwrites_without_f(self):
        self.make(VIS + ":run-001:plot:png", {"fit.png": "new"})
        self.make(VIS + ":run-002:plot:png", {"fit.png": "old", "keep.png": "k"})
        self.make(VIS + ":run-001:plot:png", {"more.png": "m"})
        status, _, err = self.pcp(VIS + ":run-001", VIS + ":run-002")
        self.assertEqual(status, 1)
        self.assertIn("fit.png exists (use -f to overwrite)", err)
        target = self.path(VIS + ":run-002:plot:png")
        with open(os.path.join(target, "fit.png")) as f:
            self.assertEqual(f.read(), "old")
        self.assertFalse(os.path.exists(os.path.join(target, "more.png")))  # nothing done
        status, _, err = self.pcp("-f", VIS + ":run-001", VIS + ":run-002")
        self.assertEqual(status, 0, err)
        with open(os.path.join(target, "fit.png")) as f:
            self.assertEqual(f.read(), "new")

    def test_interactive_asks_before_overwriting(self):
        self.make(VIS + ":run-001:plot:png", {"a.png": "new-a", "b.png": "new-b", "c.png": "c"})
        self.make(VIS + ":run-002:plot:png", {"a.png": "old-a", "b.png": "old-b"})
        status, _, err = self.pcp("-i", VIS + ":run-001", VIS + ":run-002", stdin="y\nn\n")
        self.assertEqual(status, 0, err)
        self.assertEqual(err.count("overwrite"), 2)
        target = self.path(VIS + ":run-002:plot:png")
        got = {n: open(os.path.join(target, n)).read() for n in os.listdir(target)}
        self.assertEqual(got, {"a.png": "new-a", "b.png": "old-b", "c.png": "c"})

    def test_dry_run_changes_nothing(self):
        self.make(VIS + ":run-001:geometry:obj", {"m.obj": OBJ})
        status, out, err = self.pcp("-n", VIS + ":run-001:geometry:obj", VIS + ":run-001:+:ply")
        self.assertEqual(status, 0, err)
        ply_dir = self.path(VIS + ":run-001:geometry:ply")
        self.assertEqual(out.splitlines(), [
            "mkdir " + ply_dir,
            "convert %s %s" % (self.path(VIS + ":run-001:geometry:obj:m.obj"),
                               os.path.join(ply_dir, "m.ply"))])
        self.assertFalse(os.path.exists(ply_dir))

    def test_obj_to_ply_and_off(self):
        self.make(VIS + ":run-001:geometry:obj", {"m.obj": OBJ})
        for fmt in ("ply", "off"):
            status, _, err = self.pcp(VIS + ":+:geometry:obj", VIS + ":+:+:" + fmt)
            self.assertEqual(status, 0, err)
        with open(self.path(VIS + ":run-001:geometry:ply:m.ply")) as f:
            ply = f.read().splitlines()
        header_end = ply.index("end_header")
        self.assertEqual(ply[:2], ["ply", "format ascii 1.0"])
        self.assertIn("element vertex 4", ply)
        self.assertIn("element face 3", ply)
        self.assertIn("property list uchar int vertex_indices", ply)
        self.assertEqual(ply[header_end + 1:], [
            "0 0 0", "1 0 0", "0 1 0", "0 0 1.5", "3 0 1 2", "4 0 1 3 2", "3 0 2 3"])
        with open(self.path(VIS + ":run-001:geometry:off:m.off")) as f:
            off = [l for l in f.read().splitlines() if not l.startswith("#")]
        self.assertEqual(off, ["OFF", "4 3 0", "0 0 0", "1 0 0", "0 1 0", "0 0 1.5",
                               "3 0 1 2", "4 0 1 3 2", "3 0 2 3"])

    def test_bad_obj_is_reported(self):
        self.make(VIS + ":run-001:geometry:obj", {"m.obj": "v 0 0 0\nf 1 2 9\n"})
        status, _, err = self.pcp(VIS + ":run-001:geometry:obj", VIS + ":run-001:geometry:off")
        self.assertEqual(status, 1)
        self.assertIn("m.obj:2: face vertex 2 does not exist", err)
        self.assertEqual(os.listdir(self.path(VIS + ":run-001:geometry:off")), [])

    def test_unconvertible_file_refused_before_anything(self):
        self.make(VIS + ":run-001:geometry:obj", {"m.obj": OBJ, "notes.txt": "x"})
        status, _, err = self.pcp(VIS + ":run-001:geometry:obj", VIS + ":run-001:geometry:ply")
        self.assertEqual(status, 1)
        self.assertIn("no conversion of notes.txt from obj to ply", err)
        self.assertFalse(os.path.exists(self.path(VIS + ":run-001:geometry:ply")))

    @unittest.skipUnless(shutil.which("oiiotool"), "oiiotool (openimageio-tools) missing")
    def test_tiff_to_png_keeps_pixels(self):
        tiff = self.make(VIS + ":run-001:ghost:tiff")
        subprocess.run(["oiiotool", "--pattern", "constant:color=1,0,0", "64x48", "3",
                        "-d", "uint8", "-o", os.path.join(tiff, "ghost-001.tif")], check=True)
        status, out, err = self.pcp("-v", VIS + ":+:ghost:tiff", VIS + ":+:+:png")
        self.assertEqual(status, 0, err)
        png = self.path(VIS + ":run-001:ghost:png:ghost-001.png")
        self.assertIn("convert", out)
        with open(png, "rb") as f:
            self.assertEqual(f.read(8), b"\x89PNG\r\n\x1a\n")
        ppm = os.path.join(self.tmp, "back.ppm")
        subprocess.run(["oiiotool", png, "-o", ppm], check=True)
        width, height, pixels = read_ppm(ppm)
        self.assertEqual((width, height), (64, 48))
        self.assertEqual(set(pixels), {(255, 0, 0)})
        self.assertEqual(len(pixels), 64 * 48)

    def test_image_conversion_without_oiiotool_names_it(self):
        self.make(VIS + ":run-001:ghost:tiff", {"a.tif": "not really"})
        empty = os.path.join(self.tmp, "emptybin")
        os.mkdir(empty)
        status, _, err = self.pcp(VIS + ":run-001:ghost:tiff", VIS + ":run-001:ghost:png",
                                  env=dict(self.env, PATH=empty))
        self.assertEqual(status, 1)
        self.assertIn("oiiotool", err)
        self.assertIn("openimageio-tools", err)

    def test_movie_without_ffmpeg_is_a_clear_error(self):
        self.make(VIS + ":run-001:frames:png", {"f-001.png": "x", "f-002.png": "y"})
        empty = os.path.join(self.tmp, "emptybin")
        os.mkdir(empty)
        status, out, err = self.pcp(VIS + ":run-001:frames:png", VIS + ":run-001:frames:mp4",
                                    env=dict(self.env, PATH=empty))
        self.assertEqual((status, out), (1, ""))
        self.assertIn("pcp: ffmpeg is needed", err)
        self.assertFalse(os.path.exists(self.path(VIS + ":run-001:frames:mp4")))

    def test_movie_from_frames_in_order(self):
        # A stand-in ffmpeg records the frames it is given, in order.
        fake = os.path.join(self.tmp, "fakebin")
        os.mkdir(fake)
        script = os.path.join(fake, "ffmpeg")
        with open(script, "w") as f:
            f.write('#!/bin/sh\nfor a; do out=$a; done\n'
                    'while [ $# -gt 0 ]; do [ "$1" = -i ] && pat=$2; shift; done\n'
                    'for f in "$(dirname "$pat")"/frame-*; do basename "$(readlink "$f")"; done'
                    ' > "$out"\n')
        os.chmod(script, stat.S_IRWXU)
        self.make(VIS + ":run-003:frames:png",
                  {"f-010.png": "", "f-002.png": "", "f-001.png": ""})
        env = dict(self.env, PATH=fake + os.pathsep + os.environ.get("PATH", ""))
        status, out, err = self.pcp("-v", VIS + ":+:frames:png", VIS + ":+:+:mp4", env=env)
        self.assertEqual(status, 0, err)
        self.assertIn("(3 frames)", out)
        with open(self.path(VIS + ":run-003:frames:mp4:run-003-frames.mp4")) as f:
            self.assertEqual(f.read().split(), ["f-001.png", "f-002.png", "f-010.png"])

    def test_destination_through_escaping_link_refused(self):
        self.make(VIS + ":run-001:plot:png", {"a.png": "a"})
        outside = os.path.join(self.tmp, "outside")
        os.mkdir(outside)
        os.symlink(outside, self.path("ms:out"))
        status, _, err = self.pcp("ms:dev", "ms:out")
        self.assertEqual(status, 1)
        self.assertIn("leads outside the data root", err)
        self.assertEqual(os.listdir(outside), [])
