"""Headless Chromium for the browser tests, and the pixels of its screenshots.

Chromium's own flags do the work: --screenshot and --dump-dom after a
virtual-time budget (virtual time stops while requests are pending, so
the budget is spent only once the page has its data).  WebGL goes
through SwiftShader.  Chromium (the class) drives a page in real time
over chromium's DevTools pipe: to click, and to time.
"""

import fcntl
import json
import os
import re
import shutil
import subprocess
import tempfile
import time

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--use-gl=swiftshader",
         "--enable-unsafe-swiftshader", "--hide-scrollbars", "--mute-audio",
         "--no-first-run", "--disable-extensions", "--disable-background-networking"]


def chromium(url, size=(800, 500), budget=3000, screenshot=None, dom=False, timeout=90):
    """Open url; returns the DOM text (when dom) after writing the screenshot."""
    if CHROMIUM is None:
        raise RuntimeError("chromium is not installed (Debian package chromium)")
    profile = tempfile.mkdtemp(prefix="gp-chromium-")
    try:
        command = [CHROMIUM] + FLAGS + ["--user-data-dir=" + profile,
                                        "--window-size=%d,%d" % size,
                                        "--virtual-time-budget=%d" % budget]
        if screenshot:
            command.append("--screenshot=" + screenshot)
        if dom:
            command.append("--dump-dom")
        env = dict(os.environ, HOME=profile)
        result = subprocess.run(command + [url], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                stdin=subprocess.DEVNULL, env=env, timeout=timeout,
                                universal_newlines=True)
        # A browser that crashed or gave up says so here, with the end of
        # what it printed, rather than as a page that is missing its data.
        if result.returncode != 0 or (dom and not result.stdout.strip()):
            tail = "\n".join(result.stderr.splitlines()[-15:])
            raise RuntimeError("chromium exited with status %d on %s%s:\n%s" % (
                result.returncode, url, ", with no DOM" if dom and not result.stdout.strip() else "", tail))
        return result.stdout
    finally:
        shutil.rmtree(profile, ignore_errors=True)


def ready(dom):
    """What a dumped viewer page says of itself: its data-ready value
    ("1", "error", or "missing" when the page never got that far) and the
    text of its status line, for a test's assertion and its message."""
    m = re.search(r'<body[^>]*\sdata-ready="([^"]*)"', dom)
    status = re.search(r'<[^>]*\sid="status"[^>]*>([^<]*)<', dom)
    return (m.group(1) if m else "missing",
            "status line: %r; page of %d bytes" % (status.group(1) if status else None, len(dom)))


def assert_ready(case, dom):
    """The test case fails unless the page set data-ready="1", saying what it showed instead."""
    state, why = ready(dom)
    case.assertEqual(state, "1", why)


class Chromium:
    """Headless chromium driven over its DevTools pipe (--remote-debugging-pipe:
    JSON messages ended by a NUL byte, in on fd 3, out on fd 4), so the page
    runs in real time and the bench reads its attributes while it plays."""

    def __init__(self, size):
        if CHROMIUM is None:
            raise RuntimeError("chromium is not installed (Debian package chromium)")
        self.profile = tempfile.mkdtemp(prefix="gp-chromium-")
        to_chrome_r, self.to_chrome = os.pipe()
        self.from_chrome, from_chrome_w = os.pipe()
        # Out of the way of fds 3 and 4 before they are set in the child.
        high = [fcntl.fcntl(fd, fcntl.F_DUPFD, 10) for fd in (to_chrome_r, from_chrome_w)]
        for fd in (to_chrome_r, from_chrome_w):
            os.close(fd)

        def child():
            os.dup2(high[0], 3)
            os.dup2(high[1], 4)
        command = [CHROMIUM] + FLAGS + ["--user-data-dir=" + self.profile,
                                                        "--window-size=%d,%d" % size,
                                                        "--remote-debugging-pipe", "about:blank"]
        self.process = subprocess.Popen(command, stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
                                        stderr=subprocess.DEVNULL, preexec_fn=child, pass_fds=(3, 4),
                                        env=dict(os.environ, HOME=self.profile))
        for fd in high:
            os.close(fd)
        self.next_id, self.buffer = 0, b""
        target = self.call("Target.createTarget", {"url": "about:blank"})["targetId"]
        self.session = self.call("Target.attachToTarget", {"targetId": target, "flatten": True})["sessionId"]

    def call(self, method, params=None, session=None):
        self.next_id += 1
        message = {"id": self.next_id, "method": method, "params": params or {}}
        if session:
            message["sessionId"] = session
        os.write(self.to_chrome, json.dumps(message).encode("utf-8") + b"\0")
        while True:
            while b"\0" not in self.buffer:
                chunk = os.read(self.from_chrome, 1 << 16)
                if not chunk:
                    raise RuntimeError("chromium closed its DevTools pipe")
                self.buffer += chunk
            text, self.buffer = self.buffer.split(b"\0", 1)
            reply = json.loads(text.decode("utf-8"))
            if reply.get("id") == self.next_id:
                if "error" in reply:
                    raise RuntimeError("%s: %s" % (method, reply["error"]))
                return reply.get("result", {})

    def goto(self, url):
        self.call("Page.navigate", {"url": url}, self.session)

    def attribute(self, name):
        r = self.call("Runtime.evaluate", {"expression": "document.body ? document.body.getAttribute(%s) : null"
                                           % json.dumps(name), "returnByValue": True}, self.session)
        return r.get("result", {}).get("value")

    def wait_for(self, name, seconds):
        """The body's attribute `name` once it is set, or None after `seconds`."""
        end = time.time() + seconds
        while time.time() < end:
            value = self.attribute(name)
            if value is not None:
                return value
            time.sleep(0.1)
        return None

    def evaluate(self, expression):
        """The value of a JavaScript expression in the page."""
        r = self.call("Runtime.evaluate", {"expression": expression, "returnByValue": True,
                                           "awaitPromise": True}, self.session)
        if "exceptionDetails" in r:
            raise RuntimeError("%s: %s" % (expression, r["exceptionDetails"].get("text")))
        return r.get("result", {}).get("value")

    def close(self):
        self.process.terminate()
        try:
            self.process.wait(timeout=20)
        except subprocess.TimeoutExpired:
            self.process.kill()
            self.process.wait()
        os.close(self.to_chrome)
        os.close(self.from_chrome)
        shutil.rmtree(self.profile, ignore_errors=True)


def read_image(path):
    """(width, height, RGB bytes) of an image, through oiiotool and a binary PPM."""
    folder = tempfile.mkdtemp(prefix="gp-ppm-")
    try:
        ppm = os.path.join(folder, "image.ppm")
        subprocess.run(["oiiotool", path, "--ch", "R,G,B", "-d", "uint8", "-o", ppm], check=True,
                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        with open(ppm, "rb") as f:
            data = f.read()
    finally:
        shutil.rmtree(folder, ignore_errors=True)
    fields, pos = [], 0
    while len(fields) < 4:
        while data[pos:pos + 1].isspace():
            pos += 1
        start = pos
        while not data[pos:pos + 1].isspace():
            pos += 1
        fields.append(data[start:pos])
    if fields[0] != b"P6":
        raise ValueError("%s did not become a binary PPM" % path)
    width, height = int(fields[1]), int(fields[2])
    return width, height, data[pos + 1:pos + 1 + width * height * 3]


def grey(path, box=None, step=2):
    """Grey levels of a region (x0, y0, x1, y1) of an image, every `step` pixels."""
    width, height, rgb = read_image(path)
    x0, y0, x1, y1 = box or (0, 0, width, height)
    values = []
    for y in range(y0, min(y1, height), step):
        row = rgb[y * width * 3:(y + 1) * width * 3]
        r, g, b = row[0::3], row[1::3], row[2::3]
        values += [(r[x] + g[x] + b[x]) // 3 for x in range(x0, min(x1, width), step)]
    return values


def variance(values):
    mean = sum(values) / len(values)
    return sum((v - mean) ** 2 for v in values) / len(values)


def difference(a, b):
    """The share of sampled pixels that differ by more than 8 grey levels."""
    return sum(1 for x, y in zip(a, b) if abs(x - y) > 8) / max(1, len(a))
