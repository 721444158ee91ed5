# Manual pages of the genetic tools, their config and stream formats and
# the node set (mdoc; `man -l FILE` shows one before installing).

MANPAGES += share/man/man1/gp-init.1 share/man/man1/gp-sim.1 share/man/man1/gp-select.1 \
	share/man/man1/gp-breed.1 share/man/man1/gp-evolve.1 \
	share/man/man5/gp-config.5 share/man/man5/gp-stream.5 share/man/man7/gp-nodes.7
