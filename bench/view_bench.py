"""The numbers bench/view.sh prints; see there."""

import os
import re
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


def chromium_real_time(url, size, seconds):
    """The DOM after `seconds` of real time (no virtual time: the clock is the wall's)."""
    profile = tempfile.mkdtemp(prefix="gp-chromium-")
    try:
        command = [browser.CHROMIUM] + browser.FLAGS + ["--user-data-dir=" + profile, "--window-size=%d,%d" % size,
                                                        "--timeout=%d" % (seconds * 1000), "--dump-dom", url]
        return subprocess.run(command, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, timeout=seconds + 120,
                              universal_newlines=True, env=dict(os.environ, HOME=profile)).stdout
    finally:
        shutil.rmtree(profile, ignore_errors=True)


def attribute(dom, name):
    m = re.search(r'%s="([^"]*)"' % name, dom)
    return m.group(1) if m else None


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
        server = subprocess.Popen([sys.executable, os.path.join(TOP, "bin", "gp-view"), "--port", "0", "-q"],
                                  env=env, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, universal_newlines=True)
        url = server.stdout.readline().split(" at ", 1)[1].strip().rstrip("/")
        run = BATCH + ":run-001"
        start = time.time()
        dom = chromium_real_time(url + "/view?" + urllib.parse.urlencode({"run": run, "paused": "1"}), (800, 500), 20)
        wall = time.time() - start
        first = attribute(dom, "data-first-frame")
        frames = attribute(dom, "data-frames")
        print("gp-view\tviewer, first frame of a %s-step motion (re-simulated, not cached): %s ms after the "
              "request (chromium start-up to exit: %.1f s)" % (frames or "?", first or "none", wall))
        dom = chromium_real_time(url + "/review?" + urllib.parse.urlencode({"batch": BATCH}), (1200, 760), 25)
        print("gp-view\treview grid, 3x3 motions playing in headless chromium (SwiftShader, 1200x760): "
              "%s frames/s" % (attribute(dom, "data-fps") or "none"))
    finally:
        if server:
            server.terminate()
            server.wait()
        shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    main()
