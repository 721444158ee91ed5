# The gait census (bench/census): N seeds of biped-walk judged by their
# replays.  Not part of `make test`: it evolves.  CENSUS passes options,
# e.g. make census CENSUS='-n 4 --generations=10'.
CENSUS ?=
census: deps
	@$(MAKE) --no-print-directory build
	@sh bench/census $(CENSUS)
.PHONY: census
