# Data-root tools: pipeline addresses (pipeline/), pls, pcp, prm, gp-tui.
# Python 3 standard library only; tests are tests/python/test_*.py, run by
# tests/run through tests/python/run_tap.py.

DEBS += python3 openimageio-tools tmux zsh

SCRIPTS += bin/pls bin/pcp bin/prm bin/gp-tui

MANPAGES += share/man/man1/pls.1 share/man/man1/pcp.1 share/man/man1/prm.1 \
	share/man/man1/gp-tui.1 share/man/man7/gp-address.7
