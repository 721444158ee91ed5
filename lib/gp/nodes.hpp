// Node kinds of the user's (gp-nodes(7)): definitions written as data,
// `(node NAME (args A ...) BODY)`, and compiled plug-ins loaded with dlopen.
// Both join a problem's node set, so generation, breeding, storage and
// evaluation treat them as the built-in kinds.
#pragma once
#include <string>
#include <vector>

#include "gp/config.hpp"
#include "gp/sexpr.hpp"
#include "gp/tree.hpp"

namespace gp {

// Most arguments a defined or plug-in node takes.
constexpr int kMaxDefinedArity = 16;

// Adds every `(node ...)` form of `forms` to set, in an order where each
// body's definitions come first.  Throws InputError at the offending place:
// a name already taken, an unknown node, a wrong number of inputs, a
// recursive or cyclic definition.
void define_nodes(NodeSet& set, const std::vector<Sexp>& forms, const std::string& source);
// The same for a file of definitions.
void load_node_file(NodeSet& set, const std::string& path);
// Loads a plug-in (a shared object built against share/include/gp/node-plugin.h)
// and adds its node kinds.  Throws InputError naming the file when it is
// missing, not a plug-in, of another ABI version, or registers a name
// already taken.
void load_node_plugin(NodeSet& set, const std::string& path);

// Completes a problem's node set from the config and the character: the
// config's plug-ins, the character's own (nodes ...) forms, the config's
// node files; then every node switch ("Sin 0", "clamp 1").  A switch that
// names no node (built in or defined) is refused as an unknown key.
void complete_node_set(NodeSet& set, const Config& cfg, const std::vector<Sexp>& character_forms,
                       const std::string& character_path);

}  // namespace gp
