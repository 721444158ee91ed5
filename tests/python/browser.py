"""Headless Chromium for the browser tests, and the pixels of its screenshots.

Chromium's own flags do the work: --screenshot and --dump-dom after a
virtual-time budget (virtual time stops while requests are pending, so
the budget is spent only once the page has its data).  WebGL goes
through SwiftShader.
"""

import os
import shutil
import subprocess
import tempfile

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
        result = subprocess.run(command + [url], stdout=subprocess.PIPE, stderr=subprocess.DEVNULL,
                                stdin=subprocess.DEVNULL, env=env, timeout=timeout,
                                universal_newlines=True)
        return result.stdout
    finally:
        shutil.rmtree(profile, ignore_errors=True)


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
