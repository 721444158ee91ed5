"""The numbers bench/view.sh prints; see there."""

import os
import shutil
import subprocess
import sys
import tempfile
import time
import urllib.parse

TOP = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(TOP, "tests", "python"))
import browser  # noqa: E402

BATCH = "bench:view:evolution:creature.batch-001"
WALKER_RUN = "bench:view:evolution:biped-walk.batch-001:run-001"


def walker_run(root):
    """A run holding the shipped walker (share/blends/walker.sx) as gp-sim
    scores it: 1000 steps of biped-walk, replayed by the viewer."""
    run = os.path.join(root, *WALKER_RUN.replace(".", ":").split(":"))
    for d in ("raw/text", "syntax/text"):
        os.makedirs(os.path.join(run, d))
    cfg = os.path.join(run, "raw", "text", "config.cfg")
    with open(cfg, "w") as f:
        subprocess.run([os.path.join(TOP, "bin", "gp-init"), "-c", os.path.join(TOP, "share/configs/biped-walk.cfg"),
                        "-s", "1", "--print-config"], stdout=f, check=True)
    with open(os.path.join(run, "raw", "text", "seed.txt"), "w") as f:
        f.write("1\n")
    with open(os.path.join(run, "syntax", "text", "gen-040.sx"), "w") as f:
        subprocess.run([os.path.join(TOP, "bin", "gp-sim"), "-c", cfg, "-s", "1", "-g", "40",
                        os.path.join(TOP, "share/blends/walker.sx")], stdout=f, check=True)


def main():
    tmp = tempfile.mkdtemp(prefix="gp-view-bench-")
    root = os.path.join(tmp, "root")
    os.mkdir(root)
    env = dict(os.environ, GP_DATA_ROOT=root)
    server = None
    try:
        subprocess.run([os.path.join(TOP, "bin", "gp-batch"), "-c", os.path.join(TOP, "share/configs/creature.cfg"),
                        "-n", "2", "-j", "2", "--population=20", "--generations=1", BATCH], env=env, check=True,
                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        walker_run(root)
        server = subprocess.Popen([sys.executable, os.path.join(TOP, "bin", "gp-view"), "--port", "0", "-q"],
                                  env=env, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, universal_newlines=True)
        url = server.stdout.readline().split(" at ", 1)[1].strip().rstrip("/")
        # gp-sim alone on the same motion, for the share of the first frame it is.
        start = time.time()
        subprocess.run([os.path.join(TOP, "bin", "gp-sim"), "-c", os.path.join(root, *WALKER_RUN.replace(".", ":").split(":"), "raw", "text", "config.cfg"),
                        "-s", "1", "-g", "40", "--trace", os.path.join(tmp, "walker.trace"),
                        os.path.join(TOP, "share/blends/walker.sx")], stdout=subprocess.DEVNULL, check=True)
        sim = time.time() - start
        page = browser.Chromium((800, 500))
        try:
            page.goto(url + "/view?" + urllib.parse.urlencode({"run": WALKER_RUN, "paused": "1"}))
            first = page.wait_for("data-first-frame", 120)
            frames = page.attribute("data-frames")
            print("gp-view\tviewer, first frame of a %s-step motion (re-simulated, not cached): %s ms after the "
                  "page was asked for (gp-sim --trace alone: %.0f ms)" % (frames or "?", first or "none", sim * 1000))
            page.goto(url + "/view?" + urllib.parse.urlencode({"run": WALKER_RUN, "paused": "1", "test": "0"}))
            print("gp-view\tviewer, the same motion from the cache: first frame %s ms after the page was asked for"
                  % (page.wait_for("data-first-frame", 60) or "none"))
        finally:
            page.close()
        page = browser.Chromium((1200, 760))
        try:
            page.goto(url + "/review?" + urllib.parse.urlencode({"batch": BATCH}))
            page.wait_for("data-ready", 180)
            time.sleep(5)
            fps = page.wait_for("data-fps", 30)
            print("gp-view\treview grid, 3x3 motions playing in headless chromium (SwiftShader, 1200x760): "
                  "%s frames/s over the 5 s after all nine were loaded" % (fps or "none"))
        finally:
            page.close()
    finally:
        if server:
            server.terminate()
            server.wait()
        shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    main()
