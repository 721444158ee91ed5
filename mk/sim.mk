# Physics characters (lib/sim): their man pages.  lib/sim/*.cc, the tools
# (gp-sim, gp-blend), the tests and bench/sim_bench are picked up by mk/core.mk.
MANPAGES += share/man/man5/gp-character.5 share/man/man1/gp-blend.1
