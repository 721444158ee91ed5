/*
 * node-plugin.h: the C interface of a gp toolkit node plug-in (gp-nodes(7)).
 *
 * A plug-in is a shared object that defines one function, gp_node_plugin(),
 * returning a description of the node kinds it adds: for each, the name it
 * is written and switched by, how many arguments it takes, the sensors it
 * reads (by the names the node set writes them: "time", "joint knee.l",
 * "contact foot.l", "balance x", or a regression input "x"), and a pure
 * function of those.  A config names it with `plugins FILE.so`.
 *
 *     cc -shared -fPIC -O2 -I share/include -o my-nodes.so my-nodes.c
 */
#ifndef GP_NODE_PLUGIN_H
#define GP_NODE_PLUGIN_H

#include <stddef.h> /* NULL, for sensor lists */

/* The version of this interface.  A plug-in reports the version it was
 * built with; the toolkit refuses any other. */
#define GP_NODE_ABI 1

#ifdef __cplusplus
extern "C" {
#endif

/* The value of a node: args[0 .. arity-1] are its arguments' values,
 * sensors[0 ..] the values of the sensors it named, in that order.  It
 * must be pure (the same inputs give the same value, from any thread) and
 * may return NaN or an infinity; the toolkit handles them. */
typedef double (*gp_node_eval)(const double *args, const double *sensors);

struct gp_node_kind {
	const char *name;           /* "softsign": a letter, then letters, digits, - _ . */
	int arity;                  /* arguments, 0 to 16 */
	const char *const *sensors; /* NULL-terminated list of sensor names, or NULL */
	gp_node_eval eval;
};

struct gp_node_plugin {
	int abi;                           /* GP_NODE_ABI */
	int count;                         /* kinds below */
	const struct gp_node_kind *kinds;
};

/* The one symbol a plug-in exports. */
const struct gp_node_plugin *gp_node_plugin(void);

#ifdef __cplusplus
}
#endif

#endif /* GP_NODE_PLUGIN_H */
