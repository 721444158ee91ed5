"""gp-view on a real batch evolved here: the HTTP side, its safety, the
samples export, and the pages in headless Chromium (SwiftShader WebGL)."""

import http.client
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
import unittest
import urllib.parse
import urllib.request

import browser
from gpfixture import BIN, TOP

BATCH = "lab:dev:evolution:creature.batch-001"
RUN = BATCH + ":run-001"
SECRET = "outside-the-root-secret-4711"


def snapshot(root, skip_motion=True):
    """Every file below the root with its size and mtime, but the motion cache."""
    found = {}
    for top, dirs, names in os.walk(root):
        for name in names:
            path = os.path.join(top, name)
            rel = os.path.relpath(path, root)
            if skip_motion and os.sep + "motion" + os.sep + "json" + os.sep in os.sep + rel:
                continue
            st = os.lstat(path)
            found[rel] = (st.st_size, st.st_mtime_ns)
    return found


class Shared:
    pass


def setUpModule():
    cls = Shared
    cls.tmp = tempfile.mkdtemp(prefix="gp-view-test-")
    cls.root = os.path.join(cls.tmp, "root")
    os.mkdir(cls.root)
    cls.env = dict(os.environ, GP_DATA_ROOT=cls.root)
    subprocess.run([os.path.join(BIN, "gp-batch"), "-c", os.path.join(TOP, "share/configs/creature.cfg"),
                    "-n", "2", "-j", "2", "-d", "gp-view test batch", "--population=12",
                    "--generations=2", BATCH], env=cls.env, check=True,
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, timeout=300)
    # Outside the root: a secret, and a run-shaped tree a link points to.
    cls.outside = os.path.join(cls.tmp, "outside")
    shutil.copytree(os.path.join(cls.root, "lab/dev/evolution/creature/batch-001"),
                    os.path.join(cls.outside, "batch-001"))
    for top, _, names in os.walk(cls.outside):
        for name in names:
            if name.endswith(".sx") and "syntax" in top:
                with open(os.path.join(top, name), "a") as f:
                    f.write("(ind (id %s) (gen 1) (fitness 99))\n" % SECRET)
    with open(os.path.join(cls.outside, "secret.txt"), "w") as f:
        f.write(SECRET + "\n")
    os.symlink(os.path.join(cls.outside, "batch-001"),
               os.path.join(cls.root, "lab/dev/evolution/creature/batch-666"))
    os.symlink(os.path.join(cls.outside, "batch-001", "run-001"),
               os.path.join(cls.root, "lab/dev/evolution/creature/batch-001/run-009"))
    cls.server = subprocess.Popen([sys.executable, os.path.join(BIN, "gp-view"), "--port", "0", "-q"],
                                  env=cls.env, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL,
                                  universal_newlines=True)
    line = cls.server.stdout.readline()
    cls.url = line.split(" at ", 1)[1].strip().rstrip("/")
    cls.host = urllib.parse.urlsplit(cls.url).netloc


def tearDownModule():
    cls = Shared
    cls.server.terminate()
    cls.server.wait(timeout=10)
    cls.server.stdout.close()
    shutil.rmtree(cls.tmp, ignore_errors=True)


class ViewCase(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        for name in ("tmp", "root", "env", "outside", "server", "url", "host"):
            setattr(cls, name, getattr(Shared, name))

    def request(self, method, path, body=None, headers=None):
        conn = http.client.HTTPConnection(self.host, timeout=60)
        try:
            conn.request(method, path, body=body, headers=headers or {})
            r = conn.getresponse()
            return r.status, r.read().decode("utf-8", "replace")
        finally:
            conn.close()

    def get(self, path, **query):
        return self.request("GET", path + ("?" + urllib.parse.urlencode(query) if query else ""))

    def evolve_from(self, samples, name):
        """One generation of the batch's own config seeded from SAMPLES, as
        gp-evolve --samples takes an export; the run's directory."""
        run = os.path.join(self.tmp, name)
        cfg = os.path.join(self.root, "lab/dev/evolution/creature/batch-001/data/config/text/run.cfg")
        r = subprocess.run([os.path.join(BIN, "gp-evolve"), "-c", cfg, "--samples", samples,
                            "--population=6", "--generations=1", run], env=self.env,
                           stdout=subprocess.PIPE, stderr=subprocess.PIPE, universal_newlines=True,
                           timeout=120)
        self.assertEqual(r.returncode, 0, r.stderr)
        return run

    def export(self, picks):
        return self.request("POST", "/api/export", json.dumps({"picks": picks}),
                            {"Content-Type": "application/json"})


class TestServer(ViewCase):
    def test_starts_on_localhost(self):
        self.assertTrue(self.url.startswith("http://127.0.0.1:"), self.url)

    def test_warns_on_other_bind(self):
        p = subprocess.Popen([sys.executable, os.path.join(BIN, "gp-view"), "--bind", "0.0.0.0",
                              "--port", "0", "-q"], env=self.env, stdout=subprocess.PIPE,
                             stderr=subprocess.PIPE, universal_newlines=True)
        try:
            self.assertIn("serving", p.stdout.readline())
        finally:
            p.terminate()
            _, err = p.communicate(timeout=10)
        self.assertIn("warning: listening on 0.0.0.0", err)

    def test_browse_lists_batches_runs_generations(self):
        status, text = self.get("/browse", addr="lab:dev:evolution:creature")
        self.assertEqual(status, 200)
        self.assertIn("batch-001", text)
        self.assertIn("gp-view test batch", text)
        status, text = self.get("/browse", addr=BATCH)
        self.assertIn("run-002", text)
        status, text = self.get("/browse", addr=RUN)
        self.assertIn("gen-002.sx", text)
        status, text = self.get("/browse", addr=RUN, file="gen-002.sx")
        with open(os.path.join(self.root, "lab/dev/evolution/creature/batch-001/run-001/syntax/text/gen-002.sx")) as f:
            count = sum(1 for line in f if line.startswith("(ind"))
        self.assertGreater(count, 1)
        self.assertEqual(text.count("/view?run="), count)

    def test_motion_replayed_and_cached(self):
        status, text = self.get("/api/motion", run=RUN, file="gen-002.sx", rank="2")
        self.assertEqual(status, 200, text)
        m = json.loads(text)
        self.assertTrue(m["match"], (m["recorded"], m["replayed"]))
        self.assertEqual(m["recorded"]["fitness"], m["replayed"]["fitness"])
        self.assertEqual(len(m["tests"][0]["steps"]), 1000)
        self.assertEqual(len(m["tests"][0]["poses"]), 1000 * len(m["shapes"]) * 7)
        self.assertEqual(m["address"], "lab:dev:visualisation:creature.batch-001:run-001:motion:json")
        cached = os.path.join(self.root, "lab/dev/visualisation/creature/batch-001/run-001/motion/json",
                              m["cache"])
        self.assertTrue(os.path.isfile(cached))
        status, again = self.get("/api/motion", run=RUN, file="gen-002.sx", rank="2")
        self.assertTrue(json.loads(again)["cached"])

    def test_mismatch_is_reported(self):
        # A record whose fitness was altered: the replay must say so.
        rec = os.path.join(self.root, "lab/dev/evolution/creature/batch-001/run-002/syntax/text")
        with open(os.path.join(rec, "gen-002.sx")) as f:
            line = f.readline()
        import re
        altered = re.sub(r"\(fitness [^)]*\)", "(fitness 12345)", line).replace("(id ", "(id x", 1)
        with open(os.path.join(rec, "final.sx"), "a") as f:
            f.write(altered)
        ident = re.search(r"\(id ([^)]*)\)", altered).group(1)
        status, text = self.get("/api/motion", run=BATCH + ":run-002", file="final.sx", id=ident)
        self.assertEqual(status, 200, text)
        self.assertFalse(json.loads(text)["match"])

    def test_bad_address_error_page(self):
        for query, reason in [({"addr": "lab:dev::creature"}, "is empty"),
                              ({"addr": "lab:dev:evolution:creature.nope"}, "nothing at")]:
            status, text = self.get("/browse", **query)
            self.assertIn(status, (400, 404))
            self.assertIn('id="reason"', text)
            self.assertIn(reason, text)
            self.assertNotIn("Traceback", text)
        status, text = self.get("/view", run=BATCH)
        self.assertEqual(status, 400)
        self.assertIn("not a run", text)
        status, text = self.get("/api/motion", run=RUN, file="gen-077.sx")
        self.assertEqual(status, 404)
        self.assertIn("error", json.loads(text))


class TestSafety(ViewCase):
    def assert_refused(self, status, text):
        self.assertGreaterEqual(status, 400)
        self.assertLess(status, 500, text)
        self.assertNotIn(SECRET, text)
        self.assertNotIn("Traceback", text)

    def test_dot_dot_and_encoded(self):
        before = snapshot(self.root)
        for path in ["/static/../../../../etc/passwd", "/static/%2e%2e/%2e%2e/etc/passwd",
                     "/three/..%2f..%2f..%2fetc/passwd", "/static/%2E%2E%2Fview.css",
                     "/browse?addr=" + urllib.parse.quote("lab:dev:..:x"),
                     "/browse?addr=%2e%2e", "/view?run=lab:dev:evolution:creature.batch-001:..",
                     "/api/motion?run=" + urllib.parse.quote(RUN) + "&file=..%2f..%2fraw%2ftext%2fseed.txt",
                     "/api/motion?run=" + urllib.parse.quote(RUN) + "&file=gen-001.sx&id=..%2f..%2fx"]:
            status, text = self.request("GET", path)
            self.assert_refused(status, text)
            self.assertNotIn("root:x:0", text)
        self.assertEqual(snapshot(self.root), before)

    def test_absolute_paths(self):
        for path in ["//etc/passwd", "/static//etc/passwd", "/browse?addr=/etc/passwd",
                     "/browse?addr=" + urllib.parse.quote(self.outside),
                     "/api/choices?batch=" + urllib.parse.quote(self.outside)]:
            status, text = self.request("GET", path)
            self.assert_refused(status, text)

    def test_symlinks_out_of_the_root(self):
        for path, query in [("/browse", {"addr": "lab:dev:evolution:creature.batch-666"}),
                            ("/review", {"batch": "lab:dev:evolution:creature.batch-666"}),
                            ("/browse", {"addr": BATCH + ":run-009"}),
                            ("/browse", {"addr": BATCH + ":run-009", "file": "gen-001.sx"}),
                            ("/view", {"run": BATCH + ":run-009"}),
                            ("/api/motion", {"run": BATCH + ":run-009", "file": "gen-001.sx"}),
                            ("/api/choices", {"batch": "lab:dev:evolution:creature.batch-666"})]:
            status, text = self.get(path, **query)
            self.assert_refused(status, text)
        status, text = self.get("/browse", addr=BATCH)
        self.assertNotIn("run-009", text)
        self.assertFalse(os.path.exists(os.path.join(self.outside, "batch-001", "run-001", "motion")))
        self.assertFalse(os.path.exists(os.path.join(self.root, "lab/dev/visualisation/creature/batch-001/run-009")))

    def test_only_export_writes(self):
        before = snapshot(self.root)
        for method, path in [("POST", "/browse"), ("PUT", "/api/export"), ("DELETE", "/api/motion"),
                             ("POST", "/api/motion")]:
            status, text = self.request(method, path, "{}", {"Content-Type": "application/json"})
            self.assertGreaterEqual(status, 400)
        status, text = self.request("POST", "/api/export", "picks", {"Content-Type": "text/plain"})
        self.assertEqual(status, 415)
        status, text = self.export([{"run": BATCH + ":run-009", "file": "gen-001.sx", "id": "g1.i0"}])
        self.assert_refused(status, text)
        status, text = self.export([{"run": "lab:dev:evolution:creature.batch-001:..", "file": "gen-001.sx"}])
        self.assert_refused(status, text)
        self.assertEqual(snapshot(self.root), before)


class TestExport(ViewCase):
    def picks(self, n=3):
        status, text = self.get("/api/records", run=RUN, file="gen-002.sx")
        return [{"run": RUN, "file": "gen-002.sx", "id": r["id"]} for r in json.loads(text)[:n]]

    def test_export_never_overwrites_and_seeds_gp_evolve(self):
        folder = os.path.join(self.root, "lab/dev/evolution/creature/batch-001/data/samples/text")
        os.makedirs(folder, exist_ok=True)
        with open(os.path.join(folder, "samples-001.sx"), "w") as f:
            f.write("; kept\n")
        status, text = self.export(self.picks())
        self.assertEqual(status, 200, text)
        result = json.loads(text)
        self.assertEqual(result["address"], "lab:dev:evolution:creature.batch-001:data:samples:text")
        self.assertEqual(result["file"], "samples-002.sx")
        self.assertEqual(result["count"], 3)
        with open(os.path.join(folder, "samples-001.sx")) as f:
            self.assertEqual(f.read(), "; kept\n")
        samples = os.path.join(folder, "samples-002.sx")
        with open(samples) as f:
            self.assertEqual(len(f.readlines()), 3)
        status, text = self.export(self.picks(1))
        self.assertEqual(json.loads(text)["file"], "samples-003.sx")
        # gp-evolve takes it as it is.
        run = self.evolve_from(samples, "seeded")
        with open(os.path.join(run, "raw", "text", "samples.sx")) as f:
            self.assertEqual(len(f.readlines()), 3)

    def test_export_refuses_nothing_marked(self):
        status, text = self.export([])
        self.assertEqual(status, 400)
        self.assertIn("nothing is marked", text)


class TestBrowser(ViewCase):
    def test_browse_page_in_chromium(self):
        dom = browser.chromium(self.url + "/browse?addr=" + urllib.parse.quote(BATCH), dom=True, budget=500)
        self.assertIn("run-001", dom)
        self.assertIn("gp-view test batch", dom)

    def test_viewer_draws_and_moves(self):
        shots = []
        for t in ("0", "6"):
            shot = os.path.join(self.tmp, "viewer-%s.png" % t)
            q = urllib.parse.urlencode({"run": RUN, "t": t, "ghosts": "0"})
            dom = browser.chromium(self.url + "/view?" + q, size=(700, 420), screenshot=shot, dom=True)
            browser.assert_ready(self, dom)
            self.assertIn("replayed", dom)
            self.assertNotIn("mismatch", dom)
            shots.append(browser.grey(shot, (0, 30, 340, 420)))
        self.assertGreater(browser.variance(shots[0]), 20)
        self.assertGreater(browser.difference(shots[0], shots[1]), 0.002)

    def test_review_nine_viewports(self):
        shot = os.path.join(self.tmp, "review.png")
        dom = browser.chromium(self.url + "/review?" + urllib.parse.urlencode({"batch": BATCH, "t": "4"}),
                               size=(1200, 760), screenshot=shot, dom=True, budget=4000)
        browser.assert_ready(self, dom)
        self.assertEqual(dom.count('class="cell"'), 9)
        self.assertNotIn("empty: choose a run", dom)      # nine individuals, one a cell
        self.assertEqual(dom.count("(replayed "), 9)
        for kind in ("batch", "run", "gen", "rank"):
            self.assertEqual(dom.count('<select class="%s"' % kind), 9)
        self.assertEqual(dom.count('<option value="run-002">'), 9)
        self.assertEqual(dom.count('<option value="gen-002.sx"'), 9)
        self.assertGreater(browser.variance(browser.grey(shot, (0, 120, 1200, 760), 4)), 20)
        if os.environ.get("GP_VIEW_SHOT"):
            # The README's picture: GP_VIEW_SHOT=1 python3 -m unittest test_gpview
            subprocess.run(["oiiotool", shot, "--resize", "800x507", "-o",
                            os.path.join(TOP, "share", "view", "review.png")], check=True)

    def test_exported_page_without_server(self):
        page = os.path.join(self.tmp, "page.html")
        r = subprocess.run([sys.executable, os.path.join(BIN, "gp-view"), "--export", page,
                            RUN + "@2", BATCH + ":run-002"], env=self.env,
                           stdout=subprocess.PIPE, stderr=subprocess.PIPE, universal_newlines=True)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("2 individuals", r.stderr)
        with open(page) as f:
            text = f.read()
        self.assertNotIn('src="/', text)
        self.assertNotIn("http://", text.split("<script>")[0])
        # A second server-less copy: a stopped server must not matter.
        shot = os.path.join(self.tmp, "page.png")
        dom = browser.chromium("file://" + page, size=(900, 600), screenshot=shot, dom=True, budget=2000)
        browser.assert_ready(self, dom)
        self.assertGreater(browser.variance(browser.grey(shot, (0, 120, 900, 600), 3)), 20)

    def test_export_clicked_in_the_review_page(self):
        # Mark two cells and press "export as samples", as a person would.
        page = browser.Chromium((1200, 760))
        try:
            page.goto(self.url + "/review?" + urllib.parse.urlencode({"batch": BATCH, "paused": "1"}))
            self.assertEqual(page.wait_for("data-ready", 240), "1")
            ids = page.evaluate("var m = document.querySelectorAll('.mark'); m[0].click(); m[4].click();"
                                "document.getElementById('export').click();"
                                "[0, 4].map(function (i) { return document.querySelectorAll('.celllabel span')[i]"
                                ".textContent.split(' ')[0]; })")
            end, address = time.time() + 60, None
            while address is None and time.time() < end:
                address = page.evaluate("document.getElementById('result').getAttribute('data-address')")
                time.sleep(0.2)
            shown = page.evaluate("document.getElementById('result').textContent")
            name = page.evaluate("document.getElementById('result').getAttribute('data-file')")
        finally:
            page.close()
        self.assertEqual(address, "lab:dev:evolution:creature.batch-001:data:samples:text", shown)
        self.assertIn(address, shown)
        self.assertIn("gp-evolve --samples", shown)
        samples = os.path.join(self.root, "lab/dev/evolution/creature/batch-001/data/samples/text", name)
        with open(samples) as f:
            records = [line for line in f if line.startswith("(ind")]
        self.assertEqual(len(records), 2)
        for ident in ids:
            self.assertTrue(any("(id %s)" % ident in r for r in records), ident)
        self.evolve_from(samples, "seeded-from-the-page")

    def test_export_bad_address(self):
        r = subprocess.run([sys.executable, os.path.join(BIN, "gp-view"), "--export",
                            os.path.join(self.tmp, "x.html"), BATCH + ":run-001@x"], env=self.env,
                           stdout=subprocess.PIPE, stderr=subprocess.PIPE, universal_newlines=True)
        self.assertEqual(r.returncode, 1)
        self.assertIn('after "@" comes a generation number', r.stderr)
        self.assertFalse(os.path.exists(os.path.join(self.tmp, "x.html")))


class TestDocs(unittest.TestCase):
    def test_man_page_names_every_option(self):
        with open(os.path.join(TOP, "share/man/man1/gp-view.1")) as f:
            page = f.read()
        for option in ("Fl -bind", "Fl -port", "Fl -export", "Fl q"):
            self.assertIn(option, page)
        self.assertIn("over time", page)

    def test_readme_shows_the_review_grid_the_test_made(self):
        with open(os.path.join(TOP, "README.md")) as f:
            self.assertIn("(share/view/review.png)", f.read())
        with open(os.path.join(TOP, "share/view/review.png"), "rb") as f:
            self.assertEqual(f.read(8), b"\x89PNG\r\n\x1a\n")

    def test_demo_ends_by_printing_the_gp_view_command(self):
        with open(os.path.join(TOP, "share/sh/demo")) as f:
            lines = [line.strip() for line in f if line.strip() and not line.lstrip().startswith("#")]
        self.assertRegex(lines[-1], r'^echo ".*bin/gp-view \$batch\.\$b"$')


BLEND_RUN = "lab:blend:evolution:biped-balance-blend.batch-001:run-001"


class TestOverTime(unittest.TestCase):
    """The viewer draws the fitness terms and the driving controller set over
    time, here for the shipped blend (share/blends/walk-balance.sx), scored
    in a run of its own: its second test hands over to the balance set."""

    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="gp-view-blend-")
        root = os.path.join(cls.tmp, "root")
        run = os.path.join(root, *BLEND_RUN.replace(".", ":").split(":"))
        for d in ("raw/text", "syntax/text"):
            os.makedirs(os.path.join(run, d))
        cfg = os.path.join(run, "raw", "text", "config.cfg")
        with open(cfg, "w") as f:
            subprocess.run([os.path.join(BIN, "gp-init"), "-c", os.path.join(TOP, "share/configs/biped-balance-blend.cfg"),
                            "-s", "3", "--print-config"], stdout=f, check=True)
        with open(os.path.join(run, "raw", "text", "seed.txt"), "w") as f:
            f.write("3\n")
        with open(os.path.join(run, "syntax", "text", "gen-020.sx"), "w") as f:
            subprocess.run([os.path.join(BIN, "gp-sim"), "-c", cfg, "-s", "3", "-g", "20",
                            os.path.join(TOP, "share/blends/walk-balance.sx")], stdout=f, check=True)
        env = dict(os.environ, GP_DATA_ROOT=root)
        cls.server = subprocess.Popen([sys.executable, os.path.join(BIN, "gp-view"), "--port", "0", "-q"],
                                      env=env, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL,
                                      universal_newlines=True)
        cls.url = cls.server.stdout.readline().split(" at ", 1)[1].strip().rstrip("/")

    @classmethod
    def tearDownClass(cls):
        cls.server.terminate()
        cls.server.wait(timeout=10)
        cls.server.stdout.close()
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def open(self, t, shot=None):
        q = urllib.parse.urlencode({"run": BLEND_RUN, "test": "1", "t": t, "paused": "1"})
        dom = browser.chromium(self.url + "/view?" + q, size=(1100, 700), screenshot=shot, dom=True, budget=4000)
        browser.assert_ready(self, dom)
        return dom

    def now(self, dom, term):
        m = re.search(r'<tr data-term="%s">.*?<td class="now">([^<]*)</td>' % re.escape(term), dom)
        self.assertIsNotNone(m, "no row for %s at the cursor" % term)
        return m.group(1)

    def test_terms_and_driving_set_over_time(self):
        shot = os.path.join(self.tmp, "start.png")
        start = self.open("0", shot)
        # The first step of the second test that the balance set drives.
        with urllib.request.urlopen(self.url + "/api/motion?" + urllib.parse.urlencode({"run": BLEND_RUN}),
                                    timeout=120) as r:
            motion = json.loads(r.read().decode("utf-8"))
        self.assertEqual(motion["sets"], ["walk", "balance"])
        drivers = motion["tests"][1]["driver"]
        self.assertIn(1, drivers)
        late = self.open("%.3f" % ((drivers.index(1) + 0.4) * motion["dt"]))
        self.assertIn('data-driver="0"', start)
        self.assertIn("driving: walk (set 0)", start)
        self.assertIn('data-driver="1"', late)
        self.assertIn("driving: balance (set 1)", late)
        # Every fitness term of the character, and the running fitness, at the cursor.
        for term in ("fitness", "distance", "xmax", "high", "low", "zdir", "ydir", "early", "short"):
            self.now(start, term)
        self.assertNotEqual(self.now(start, "fitness"), self.now(late, "fitness"))
        self.assertNotEqual(self.now(start, "early"), self.now(late, "early"))
        # The chart's pixels: both sets' colours in its top band, and the lines.
        x, y, w, h = (int(v) for v in re.search(r'data-chart="([^"]*)"', start).group(1).split(","))
        width, height, rgb = browser.read_image(shot)

        def at(px, py):
            i = (py * width + px) * 3
            return tuple(rgb[i:i + 3])
        band = {at(px, y + 6) for px in range(x + 2, x + w - 2)}
        self.assertIn((208, 216, 232), band, "set 0 in the band")
        self.assertIn((240, 208, 160), band, "set 1 in the band")
        lines = {at(px, py) for px in range(x + 2, x + w - 2, 2) for py in range(y + 18, y + h - 2, 2)}
        self.assertGreater(len(lines), 12, "the term lines are drawn")
        self.assertTrue(any(max(c) < 60 for c in lines), "the running fitness (black) is drawn")


if __name__ == "__main__":
    unittest.main()
