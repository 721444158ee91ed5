# Node kinds of the user's (lib/gp/nodes.cc): the plug-in header, the
# example plug-in and definitions in share/, and gp-nodes(7).
CPPFLAGS += -Ishare/include
LDLIBS   += -ldl
MANPAGES += share/man/man7/gp-nodes.7
