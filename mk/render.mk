# ghost-render (built by core.mk from bin/ghost-render.cc and lib/render),
# the gp-plot script and their manual pages.

DEBS += gnuplot-nox

SCRIPTS  += bin/gp-plot
MANPAGES += share/man/man1/ghost-render.1 share/man/man1/gp-plot.1
