# gp toolkit — the whole build in one file.
#
#   make build     the C++ tools (bin/*.cc) and the example node plug-in
#   make test      build (in parallel), then every test: tests/run
#   make bench     the benchmarks (bench/run); make census: the gait census;
#                  make ablate: the ablation table of the means for walking
#   make demo      a demo data root (share/sh/demo)
#   make install   tools, data and man pages under PREFIX
#   make deps      the Debian packages below (as root; otherwise prints them)
#   make fuzz      the readers under libFuzzer, FUZZ_SECONDS a target (clang)

# The version, for every tool: C++ (GP_VERSION), the sh drivers (through
# gp-init/gp-address --version) and the Python tools (gppipe reads the file).
VERSION    := $(shell cat VERSION)
PREFIX     ?= /usr/local
BINDIR      = $(PREFIX)/bin
SHAREDIR    = $(PREFIX)/share/gp
MANDIR      = $(PREFIX)/share/man
INCLUDEDIR  = $(PREFIX)/include

CXX        ?= g++
CXXFLAGS   ?= -O2 -g
# No fused multiply-add contraction: where the target has FMA (arm64), fusing
# would round differently from x86-64 and break byte-identical results.
CXXFLAGS   += -std=c++17 -Wall -Wextra -Wno-unused-parameter -pthread -ffp-contract=off
CPPFLAGS   += -Ilib -Ishare/include -DGP_VERSION=\"$(VERSION)\" -DdDOUBLE -MMD -MP
LDLIBS     += -pthread -ldl

# Debian packages: the compiler and libraries; the drivers' tools (GNU
# parallel, procps; flock and setsid from util-linux; strip and size from
# binutils); the data-root tools (python3, oiiotool, tmux, zsh for a test);
# gp-plot (gnuplot); gp-view and its tests (three.js, chromium, ffmpeg);
# batches on Slurm, whose test starts a single-node Slurm of its own;
# strace, which counts the processes a run starts (a test, make bench).
DEBS = g++ make gawk libgtest-dev libode-dev libosmesa6-dev libopenimageio-dev \
	parallel procps util-linux binutils strace \
	python3 openimageio-tools tmux zsh \
	gnuplot-nox \
	libjs-three chromium ffmpeg \
	slurm-wlm munge

# The library: every C++ program links all of it.
LIB_SRC    = $(wildcard lib/gp/*.cc lib/problems/*.cc lib/sim/*.cc lib/render/*.cc)
LIB_OBJ    = $(LIB_SRC:.cc=.o)
LIBGP      = lib/libgp.a
LIB_LIBS   = -lode -lOSMesa -lOpenImageIO -lOpenImageIO_Util

# bin/NAME from bin/NAME.cc; GoogleTest binaries from tests/unit/test_*.cc;
# benchmarks from bench/*.cc; the example node plug-in (share/plugins/README).
TOOL_SRC   = $(wildcard bin/*.cc)
PROGRAMS   = $(TOOL_SRC:.cc=)
TEST_SRC   = $(wildcard tests/unit/test_*.cc)
UNIT_TESTS = $(TEST_SRC:.cc=)
BENCH_SRC  = $(wildcard bench/*.cc)
BENCHES    = $(BENCH_SRC:.cc=)
NODE_PLUGINS = share/plugins/waves.so
# Test programs that are no GoogleTest binary: the replay of the kept fuzz
# inputs (tests/fuzz), run by tests/sh/fuzz.t.
TEST_TOOLS = tests/fuzz/replay

# Scripts installed beside the programs: the sh drivers, gp-plot, and the
# Python data-root tools (pipeline/).
SCRIPTS    = bin/gp-evolve bin/gp-batch bin/gp-plot \
	bin/pls bin/pcp bin/prm bin/gp-tui bin/gp-view
MANPAGES   = $(wildcard share/man/man1/*.1 share/man/man5/*.5 share/man/man7/*.7)

all: build

build: $(PROGRAMS) $(NODE_PLUGINS)

$(LIBGP): $(LIB_OBJ)
	rm -f $@
	ar rcs $@ $(LIB_OBJ)

bin/%: bin/%.o $(LIBGP)
	$(CXX) $(CXXFLAGS) -o $@ $< $(LIBGP) $(LIB_LIBS) $(LDLIBS)

tests/unit/test_%: tests/unit/test_%.o $(LIBGP)
	$(CXX) $(CXXFLAGS) -o $@ $< $(LIBGP) -lgtest -lgtest_main $(LIB_LIBS) $(LDLIBS)

bench/%: bench/%.o $(LIBGP)
	$(CXX) $(CXXFLAGS) -o $@ $< $(LIBGP) $(LIB_LIBS) $(LDLIBS)

share/plugins/%.so: share/plugins/%.c share/include/gp/node-plugin.h
	$(CC) -shared -fPIC -O2 -ffp-contract=off -Ishare/include -o $@ $< -lm

tests/fuzz/replay: tests/fuzz/replay.o tests/fuzz/targets.o $(LIBGP)
	$(CXX) $(CXXFLAGS) -o $@ tests/fuzz/replay.o tests/fuzz/targets.o $(LIBGP) $(LIB_LIBS) $(LDLIBS)

-include $(LIB_OBJ:.o=.d) $(TOOL_SRC:.cc=.d) $(TEST_SRC:.cc=.d) $(BENCH_SRC:.cc=.d) tests/fuzz/replay.d tests/fuzz/targets.d

# The objects of the tools, tests and benchmarks are kept after linking (make
# would delete them as intermediate), so a change to the library relinks them
# without compiling each again.
.SECONDARY: $(TOOL_SRC:.cc=.o) $(TEST_SRC:.cc=.o) $(BENCH_SRC:.cc=.o)

deps:
	@missing=""; for p in $(DEBS); do \
	  dpkg-query -W -f='$${Status}\n' $$p 2>/dev/null | grep -q 'install ok installed' || missing="$$missing $$p"; \
	done; \
	if [ -z "$$missing" ]; then exit 0; fi; \
	if [ "$$(id -u)" = 0 ]; then \
	  log=$(CURDIR)/deps.log; : >"$$log"; \
	  echo "make deps: installing$$missing (apt-get's output in $$log)" >&2; \
	  echo "make deps: apt-get update" >&2; \
	  apt-get update -qq >>"$$log" 2>&1 || { echo "make deps: apt-get update failed, see $$log" >&2; exit 1; }; \
	  for p in $$missing; do \
	    echo "make deps: installing $$p" >&2; \
	    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq $$p >>"$$log" 2>&1 || \
	      { echo "make deps: installing $$p failed, see $$log" >&2; exit 1; }; \
	  done; \
	else \
	  echo "make deps: run as root: apt-get install$$missing" >&2; exit 1; \
	fi

# The build step of test and bench runs one job a core unless make was
# given -j already; -Otarget keeps each target's commands and messages
# together, so parallel jobs never interleave their lines.
JOBS = $(if $(filter -j%,$(MAKEFLAGS)),,-j$$(nproc 2>/dev/null || echo 1))
SUBMAKE = $(MAKE) --no-print-directory -Otarget $(JOBS)

test: deps
	@$(SUBMAKE) build $(UNIT_TESTS) $(TEST_TOOLS)
	@sh tests/run $(UNIT_TESTS)

bench: deps
	@$(SUBMAKE) build $(BENCHES)
	@sh bench/run

demo: deps
	@$(SUBMAKE) build
	@sh share/sh/demo

# The gait census (bench/census): N seeds of biped-stride, from a seeded
# start (share/configs/biped-stride-seeded.cfg), judged by their
# replays.  Not part of `make test`: it evolves.  CENSUS passes options,
# e.g. make census CENSUS='-n 4 --generations=10'.
CENSUS ?=
census: deps
	@$(SUBMAKE) build
	@sh bench/census $(CENSUS)

# The ablation table (bench/ablate): the census of the baseline and of one
# variant a means for walking (bench/ablation/variants), at one budget.
# Not part of `make test`.  ABLATE passes options; the default is the
# budget of the table in README.md, population 150 x 15 generations x
# 1000 steps, 4 seeds, -j 1 (about 40 CPU minutes).
ABLATE ?= -n 4 -j 1 --population=150 --generations=15
ablate: deps
	@$(SUBMAKE) build
	@sh bench/ablate $(ABLATE)

# Fuzzing the readers (tests/fuzz/targets.hpp): the config, character and
# record readers under libFuzzer with AddressSanitizer and UBSan, built by
# clang (FUZZ_DEBS, installed by `make fuzz` alone; nothing else needs
# clang) into fuzz-out/.  `make fuzz` runs each target FUZZ_SECONDS under
# nice, from the kept inputs (tests/fuzz/corpus/TARGET) and the shipped
# configs and characters; new inputs go to fuzz-out/TARGET/corpus, a crash,
# hang, leak or broken round trip to fuzz-out/TARGET/crash-* (timeout-*,
# leak-* ...), and the command fails.  `make fuzz-keep` merges what was
# found into the kept inputs, keeping only those that add coverage; the
# replay of every kept input runs in `make test` (tests/sh/fuzz.t).  A
# crash, once fixed, is kept as it is under tests/fuzz/regress/TARGET/.
FUZZ_DEBS    = clang libclang-rt-14-dev
FUZZ_CXX     = clang++
FUZZ_SECONDS = 60
FUZZ_TARGETS = config character records
FUZZ_FLAGS   = -O1 -g -std=c++17 -pthread -ffp-contract=off -fsanitize=address,undefined -fno-sanitize-recover=undefined
FUZZ_SRC     = $(wildcard lib/gp/*.cc lib/problems/*.cc lib/sim/*.cc) tests/fuzz/targets.cc
FUZZ_OBJ     = $(patsubst %.cc,fuzz-out/obj/%.o,$(FUZZ_SRC))
FUZZ_BINS    = $(FUZZ_TARGETS:%=fuzz-out/fuzz-%)
FUZZ_LIBS    = -lode -ldl -pthread
FUZZ_RUN     = -max_total_time=$(FUZZ_SECONDS) -timeout=10 -rss_limit_mb=1024 -max_len=65536 -print_final_stats=1

fuzz-deps:
	@$(MAKE) --no-print-directory deps DEBS="$(FUZZ_DEBS)"

fuzz-out/obj/%.o: %.cc
	@mkdir -p $(@D)
	$(FUZZ_CXX) $(FUZZ_FLAGS) -fsanitize=fuzzer-no-link $(CPPFLAGS) -c -o $@ $<
-include $(FUZZ_OBJ:.o=.d)

fuzz-out/fuzz-%: tests/fuzz/libfuzzer.cc $(FUZZ_OBJ)
	$(FUZZ_CXX) $(FUZZ_FLAGS) -fsanitize=fuzzer -Ilib -DFUZZ_TARGET=$* -o $@ $< $(FUZZ_OBJ) $(FUZZ_LIBS)

fuzz-build: fuzz-deps
	@$(MAKE) --no-print-directory $(FUZZ_BINS)

# The seeds: the kept inputs (tests/fuzz/corpus/TARGET.tar.gz, unpacked
# into fuzz-out/TARGET/kept), the kept crashes (tests/fuzz/regress/TARGET)
# and the shipped configs and characters; the words of each format in
# tests/fuzz/dict/TARGET.dict.
FUZZ_SEEDS_config    = share/configs
FUZZ_SEEDS_character = share/characters
FUZZ_SEEDS_records   =
fuzz: fuzz-build
	@for t in $(FUZZ_TARGETS); do \
	  case $$t in config) seeds="$(FUZZ_SEEDS_config)";; character) seeds="$(FUZZ_SEEDS_character)";; records) seeds="$(FUZZ_SEEDS_records)";; esac; \
	  rm -rf fuzz-out/$$t/kept && mkdir -p fuzz-out/$$t/corpus fuzz-out/$$t/kept tests/fuzz/regress/$$t && \
	  { [ ! -f tests/fuzz/corpus/$$t.tar.gz ] || tar -xzf tests/fuzz/corpus/$$t.tar.gz -C fuzz-out/$$t/kept; } || exit 1; \
	  echo "make fuzz: $$t for $(FUZZ_SECONDS) s" >&2; \
	  nice -n 19 ./fuzz-out/fuzz-$$t $(FUZZ_RUN) -dict=tests/fuzz/dict/$$t.dict -artifact_prefix=fuzz-out/$$t/ \
	    fuzz-out/$$t/corpus fuzz-out/$$t/kept tests/fuzz/regress/$$t $$seeds >fuzz-out/$$t.log 2>&1; \
	  st=$$?; tail -n 12 fuzz-out/$$t.log >&2; \
	  found=$$(ls fuzz-out/$$t/ | grep -E '^(crash|leak|timeout|oom|slow-unit)-' | sed "s|^|fuzz-out/$$t/|"); \
	  [ -z "$$found" ] || echo "make fuzz: $$t found: $$found" >&2; \
	  [ $$st -eq 0 ] || failed="$$failed $$t"; \
	done; \
	[ -z "$$failed" ] || { echo "make fuzz: failed:$$failed (see fuzz-out/TARGET.log)" >&2; exit 1; }

# Merges what `make fuzz` found into the kept inputs: of the kept and the
# new inputs, those that add coverage to the shipped seeds' make a fresh,
# minimised set, packed (reproducibly) as tests/fuzz/corpus/TARGET.tar.gz.
fuzz-keep: fuzz-build
	@for t in $(FUZZ_TARGETS); do \
	  case $$t in config) seeds="$(FUZZ_SEEDS_config)";; character) seeds="$(FUZZ_SEEDS_character)";; records) seeds="$(FUZZ_SEEDS_records)";; esac; \
	  rm -rf fuzz-out/$$t/min fuzz-out/$$t/kept && mkdir -p fuzz-out/$$t/min fuzz-out/$$t/kept fuzz-out/$$t/corpus && \
	  { [ ! -f tests/fuzz/corpus/$$t.tar.gz ] || tar -xzf tests/fuzz/corpus/$$t.tar.gz -C fuzz-out/$$t/kept; } || exit 1; \
	  for f in $$seeds; do cp $$f/* fuzz-out/$$t/min/ || exit 1; done; \
	  ls fuzz-out/$$t/min >fuzz-out/$$t/seeds.lst; \
	  nice -n 19 ./fuzz-out/fuzz-$$t -merge=1 -timeout=10 -rss_limit_mb=1024 -max_len=65536 fuzz-out/$$t/min \
	    fuzz-out/$$t/kept fuzz-out/$$t/corpus >fuzz-out/$$t-merge.log 2>&1 || { tail fuzz-out/$$t-merge.log >&2; exit 1; }; \
	  (cd fuzz-out/$$t/min && xargs rm -f <../seeds.lst) && \
	  tar --sort=name --mtime=@0 --owner=0 --group=0 --numeric-owner -C fuzz-out/$$t/min -cf - . | gzip -9n \
	    >tests/fuzz/corpus/$$t.tar.gz || exit 1; \
	  echo "make fuzz-keep: $$t: $$(ls fuzz-out/$$t/min | wc -l) inputs, $$(wc -c <tests/fuzz/corpus/$$t.tar.gz) bytes packed" >&2; \
	done

# The instrumented objects are kept between runs.
.SECONDARY: $(FUZZ_OBJ)

# The tools, the data (with the node definitions, the plug-in's source,
# README and build), the pipeline module, the plug-in header and the man pages.
install: build
	mkdir -p $(DESTDIR)$(BINDIR) $(DESTDIR)$(SHAREDIR)/pipeline $(DESTDIR)$(SHAREDIR)/plugins \
	  $(DESTDIR)$(INCLUDEDIR)/gp $(DESTDIR)$(MANDIR)/man1 $(DESTDIR)$(MANDIR)/man5 $(DESTDIR)$(MANDIR)/man7
	for f in $(PROGRAMS) $(SCRIPTS); do cp $$f $(DESTDIR)$(BINDIR)/; done
	cp -R share/characters share/mocap share/configs share/blends share/awk share/sh share/view share/nodes VERSION $(DESTDIR)$(SHAREDIR)/
	cp pipeline/*.py $(DESTDIR)$(SHAREDIR)/pipeline/
	cp share/plugins/README share/plugins/*.c $(NODE_PLUGINS) $(DESTDIR)$(SHAREDIR)/plugins/
	cp share/include/gp/node-plugin.h $(DESTDIR)$(INCLUDEDIR)/gp/
	for m in $(MANPAGES); do s=$${m##*.}; cp $$m $(DESTDIR)$(MANDIR)/man$$s/; done

clean:
	rm -f $(PROGRAMS) $(UNIT_TESTS) $(BENCHES) $(NODE_PLUGINS) $(LIBGP) \
	  lib/*/*.o lib/*/*.d bin/*.o bin/*.d tests/unit/*.o tests/unit/*.d bench/*.o bench/*.d \
	  $(TEST_TOOLS) tests/fuzz/*.o tests/fuzz/*.d
	rm -rf fuzz-out/obj $(FUZZ_BINS)

.PHONY: all build deps test bench demo census ablate install clean fuzz fuzz-build fuzz-deps fuzz-keep
