# The C++ libraries, the tools built from bin/*.cc, and GoogleTest binaries
# from tests/unit/test_*.cc.  Every C++ program links the whole library.

DEBS += libode-dev libosmesa6-dev libopenimageio-dev parallel procps
# The drivers: flock and setsid (util-linux), strip and size (binutils).
DEBS += util-linux binutils

LIB_SRC  = $(wildcard lib/gp/*.cc lib/problems/*.cc lib/sim/*.cc lib/render/*.cc)
LIB_OBJ  = $(LIB_SRC:.cc=.o)
LIBGP    = lib/libgp.a
LIB_LIBS = -lode -lOSMesa -lOpenImageIO -lOpenImageIO_Util

TOOL_SRC  = $(wildcard bin/*.cc)
PROGRAMS += $(TOOL_SRC:.cc=)
TEST_SRC  = $(wildcard tests/unit/test_*.cc)
UNIT_TESTS += $(TEST_SRC:.cc=)
BENCH_SRC = $(wildcard bench/*.cc)
BENCHES  += $(BENCH_SRC:.cc=)
CLEAN    += $(LIBGP) lib/*/*.d bin/*.d tests/unit/*.d bench/*.d

CPPFLAGS += -MMD -MP

$(LIBGP): $(LIB_OBJ)
	rm -f $@
	ar rcs $@ $(LIB_OBJ)

bin/%: bin/%.o $(LIBGP)
	$(CXX) $(CXXFLAGS) -o $@ $< $(LIBGP) $(LIB_LIBS) $(LDLIBS)

tests/unit/test_%: tests/unit/test_%.o $(LIBGP)
	$(CXX) $(CXXFLAGS) -o $@ $< $(LIBGP) -lgtest -lgtest_main $(LIB_LIBS) $(LDLIBS)

bench/%: bench/%.o $(LIBGP)
	$(CXX) $(CXXFLAGS) -o $@ $< $(LIBGP) $(LIB_LIBS) $(LDLIBS)

-include $(LIB_OBJ:.o=.d) $(TOOL_SRC:.cc=.d) $(TEST_SRC:.cc=.d) $(BENCH_SRC:.cc=.d)
SCRIPTS += bin/gp-evolve
SCRIPTS += bin/gp-batch
MANPAGES += share/man/man1/gp-batch.1 share/man/man1/gp-address.1
MANPAGES += share/man/man7/gp-toolkit.7
