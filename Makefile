# gp toolkit — plain Makefile.  Parts of the tree add their own rules in mk/*.mk.

# The version, for every tool: C++ (GP_VERSION), the sh drivers (through
# gp-init/gp-address --version) and the Python tools (gppipe reads the file).
VERSION   := $(shell cat VERSION)
PREFIX    ?= /usr/local
BINDIR     = $(PREFIX)/bin
LIBEXECDIR = $(PREFIX)/libexec/gp
SHAREDIR   = $(PREFIX)/share/gp
MANDIR     = $(PREFIX)/share/man

CXX       ?= g++
CXXFLAGS  ?= -O2 -g
# No fused multiply-add contraction: where the target has FMA (arm64), fusing
# would round differently from x86-64 and break byte-identical results.
CXXFLAGS  += -std=c++17 -Wall -Wextra -Wno-unused-parameter -pthread -ffp-contract=off
CPPFLAGS  += -Ilib -DGP_VERSION=\"$(VERSION)\" -DdDOUBLE
LDLIBS    += -pthread

# Debian packages the project needs; each mk/*.mk adds its own.
DEBS = g++ make gawk libgtest-dev

# Built programs (bin/NAME from bin/NAME.cc) and scripts; mk/*.mk append.
PROGRAMS =
SCRIPTS  =
MANPAGES =
UNIT_TESTS =
BENCHES =
CLEAN =

all: build

include mk/*.mk

build: $(PROGRAMS)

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

test: deps
	@$(MAKE) --no-print-directory build $(UNIT_TESTS)
	@sh tests/run $(UNIT_TESTS)

bench: deps
	@$(MAKE) --no-print-directory build $(BENCHES)
	@sh bench/run

demo: deps
	@$(MAKE) --no-print-directory build
	@sh share/sh/demo

install: build
	mkdir -p $(DESTDIR)$(BINDIR) $(DESTDIR)$(SHAREDIR) $(DESTDIR)$(MANDIR)/man1 $(DESTDIR)$(MANDIR)/man5 $(DESTDIR)$(MANDIR)/man7
	for f in $(PROGRAMS) $(SCRIPTS); do cp $$f $(DESTDIR)$(BINDIR)/; done
	cp -R share/characters share/mocap share/configs share/blends share/awk share/sh share/view VERSION $(DESTDIR)$(SHAREDIR)/
	mkdir -p $(DESTDIR)$(SHAREDIR)/pipeline && cp pipeline/*.py $(DESTDIR)$(SHAREDIR)/pipeline/
	for m in $(MANPAGES); do s=$${m##*.}; cp $$m $(DESTDIR)$(MANDIR)/man$$s/; done

clean:
	rm -f $(PROGRAMS) $(UNIT_TESTS) $(BENCHES) $(CLEAN) lib/*/*.o bin/*.o tests/unit/*.o bench/*.o

.PHONY: all build deps test bench demo install clean
