# Physics characters (lib/sim): their man page.  lib/sim/*.cc, the tests and
# bench/sim_bench are picked up by mk/core.mk.
MANPAGES += share/man/man5/gp-character.5
