# Node kinds of the user's (lib/gp/nodes.cc): the plug-in header, the
# example plug-in and definitions in share/, and gp-nodes(7).
CPPFLAGS += -Ishare/include
LDLIBS   += -ldl

# The example plug-in, built as share/plugins/README says.
NODE_PLUGINS = share/plugins/waves.so
CLEAN += $(NODE_PLUGINS)
build: $(NODE_PLUGINS)
share/plugins/%.so: share/plugins/%.c share/include/gp/node-plugin.h
	$(CC) -shared -fPIC -O2 -ffp-contract=off -Ishare/include -o $@ $< -lm

# Installed beside the other data: the definitions, the plug-in (source,
# README and build), and the header under PREFIX/include.
INCLUDEDIR = $(PREFIX)/include
install: install-nodes
install-nodes: build
	mkdir -p $(DESTDIR)$(SHAREDIR)/plugins $(DESTDIR)$(INCLUDEDIR)/gp
	cp -R share/nodes $(DESTDIR)$(SHAREDIR)/
	cp share/plugins/README share/plugins/*.c $(NODE_PLUGINS) $(DESTDIR)$(SHAREDIR)/plugins/
	cp share/include/gp/node-plugin.h $(DESTDIR)$(INCLUDEDIR)/gp/
.PHONY: install-nodes
