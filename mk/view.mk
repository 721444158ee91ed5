# gp-view: the browser viewer's server (pipeline/gpview.py), its page
# scripts (share/view/) and three.js from Debian's libjs-three; headless
# chromium runs its tests (tests/python/test_gpview.py).

DEBS += libjs-three chromium ffmpeg

SCRIPTS  += bin/gp-view
MANPAGES += share/man/man1/gp-view.1
