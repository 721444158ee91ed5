// Defined and plug-in node kinds: reading definitions, loading plug-ins,
// and expanding defined nodes into the trees that evaluation runs.
#include "gp/nodes.hpp"

#include <dlfcn.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>

#include "gp/node-plugin.h"

namespace gp {

// ---------------------------------------------------------------------------
// Expansion

namespace {

struct Expander {
	const NodeSet& set;
	const std::vector<const Tree*>* adfs = nullptr;  // the individual's ADF bodies
	uint32_t next_slot = 0;
	using Bindings = std::vector<std::vector<Node>>;

	static bool has_side_effect(const std::vector<Node>& v) {
		for (const Node& n : v)
			if (n.op == Op::Set) return true;
		return false;
	}

	// Appends the subtree of src at i to out: Arg nodes replaced by their
	// bindings, defined nodes by their bodies.
	void run(const Tree& src, size_t i, std::vector<Node>& out, const Bindings* args) {
		const Node& n = src.nodes[i];
		if (n.op == Op::Arg) {
			const std::vector<Node>& a = (*args)[n.index];
			out.insert(out.end(), a.begin(), a.end());
			return;
		}
		if (n.op != Op::Call || n.index >= set.definitions().size()) {
			out.push_back(n);
			size_t c = i + 1;
			for (int k = 0; k < n.arity; k++) run(src, c, out, args), c += src.nodes[c].size;
			return;
		}
		const Definition& d = set.definitions()[n.index];
		const Tree* body = &d.body;
		if (d.evolved >= 0) {
			body = adfs && size_t(d.evolved) < adfs->size() ? (*adfs)[size_t(d.evolved)] : nullptr;
			if (!body || body->nodes.empty()) {  // no body to run: no value
				out.push_back(Node{Op::Const, 0, 0, 1, NAN});
				return;
			}
		}
		Bindings given(n.arity);
		size_t c = i + 1;
		for (int k = 0; k < n.arity; k++) run(src, c, given[k], args), c += src.nodes[c].size;
		if (d.fn) {
			// The plug-in's function of its arguments, then of its sensors.
			Node call{Op::Native, uint8_t(n.arity + int(d.sensors.size())), uint16_t(n.arity), 1, 0};
			std::memcpy(&call.value, &d.fn, sizeof d.fn);
			out.push_back(call);
			for (const auto& g : given) out.insert(out.end(), g.begin(), g.end());
			for (int slot : d.sensors) out.push_back(Node{Op::Input, 0, uint16_t(slot), 1, 0});
			return;
		}
		// Each argument is computed once: an argument that is a leaf, or
		// free of side effects and used at most once, is written in place;
		// any other is stored in a local slot first, in argument order.
		std::vector<int> uses(n.arity, 0);
		for (const Node& b : body->nodes)
			if (b.op == Op::Arg && b.index < uses.size()) uses[b.index]++;
		Bindings bound(n.arity);
		std::vector<std::pair<uint16_t, int>> lets;  // slot, argument
		for (int k = 0; k < n.arity; k++) {
			const std::vector<Node>& g = given[k];
			bool leaf = g.size() == 1 && (g[0].op == Op::Const || g[0].op == Op::Input || g[0].op == Op::Local);
			if (leaf || (uses[k] <= 1 && !has_side_effect(g))) {
				bound[k] = std::move(given[k]);
				continue;
			}
			if (next_slot >= 65535) throw std::runtime_error("tree too large to expand: over 65535 stored arguments");
			uint16_t slot = uint16_t(next_slot++);
			lets.emplace_back(slot, k);
			bound[k] = {Node{Op::Local, 0, slot, 1, 0}};
		}
		for (size_t l = 0; l < lets.size(); l++) out.push_back(Node{Op::Let, 2, 0, 1, 0});
		if (!body->nodes.empty()) run(*body, 0, out, &bound);
		for (size_t l = lets.size(); l-- > 0;) {
			out.push_back(Node{Op::Store, 1, lets[l].first, 1, 0});
			const std::vector<Node>& g = given[lets[l].second];
			out.insert(out.end(), g.begin(), g.end());
		}
	}
};

bool has_calls(const Tree& t) {
	for (const Node& n : t.nodes)
		if (n.op == Op::Call) return true;
	return false;
}

}  // namespace

Tree NodeSet::expand(const Tree& t) const { return expand(t, {}); }

bool NodeSet::needs_expanding(const Tree& t) const { return !defs_.empty() && has_calls(t); }

Tree NodeSet::expand(const Tree& t, const std::vector<const Tree*>& adfs) const {
	if (!needs_expanding(t)) return t;
	Expander e{*this, &adfs};
	Tree out;
	out.nodes.reserve(t.size() * 2);
	e.run(t, 0, out.nodes, nullptr);
	fix_sizes(out);
	return out;
}

void NodeSet::add_adfs(int count, int arity, int limit) {
	if (count <= 0) return;
	if (adf_count_ > 0) throw std::logic_error("add_adfs called twice");
	if (arity < 0 || arity > kMaxDefinedArity)
		throw std::runtime_error("adfArgs must be from 0 to " + std::to_string(kMaxDefinedArity));
	// The bodies' scope: this set as it is (so no ADF calls another), with
	// no side effects, and the arguments a0 ... as terminals.
	auto scope = std::make_shared<NodeSet>(*this);
	for (NodeKind& k : scope->kinds_)
		if (k.op == Op::Set) k.enabled = false;
	for (int a = 0; a < arity; a++) scope->add_argument("a" + std::to_string(a), a);
	if (scope->terminals().empty()) throw std::runtime_error("an ADF body needs a terminal: adfArgs 0 and no terminal on");
	for (int k = 0; k < count; k++) {
		Definition d;
		d.name = adf_name(k);
		if (find(d.name)) throw std::runtime_error("node '" + d.name + "' is already a node of this problem");
		d.arity = arity;
		d.evolved = k;
		d.origin = "adfs";
		add_definition(std::move(d));
	}
	adf_count_ = count, adf_limit_ = limit;
	adf_scope_ = std::move(scope);
}

// ---------------------------------------------------------------------------
// Definitions as data

namespace {

bool valid_name(const std::string& s) {
	if (s.empty() || !std::isalpha((unsigned char)s[0])) return false;
	for (char c : s)
		if (!(std::isalnum((unsigned char)c) || c == '_' || c == '-' || c == '.')) return false;
	return true;
}

// Why `name` cannot be a new node kind of set, or "" when it can.
std::string name_taken(const NodeSet& set, const std::string& name) {
	if (set.find(name) || set.takes_param(name) || set.has_config_name(name) || is_node_config_name(name))
		return "is already a node of this problem";
	if (!could_name_node(name)) return "is a config key";
	return "";
}

std::string inputs_text(int n) { return std::to_string(n) + (n == 1 ? " input" : " inputs"); }

// A body in the node set (plus the arguments in scope), keeping the places
// of the file for messages.
void body_into(const NodeSet& scope, const Sexp& s, const std::string& source, std::vector<Node>& out, int depth) {
	if (depth > 1000) throw InputError(source, s.line, s.col, "body nested too deeply");
	if (s.is_atom()) {
		double v;
		if (parse_number(s.atom, v)) {
			if (!std::isfinite(v)) throw InputError(source, s.line, s.col, "constant '" + s.atom + "' is not finite");
			out.push_back(Node{Op::Const, 0, 0, 1, v});
			return;
		}
		const NodeKind* k = scope.find(s.atom);
		if (!k) throw InputError(source, s.line, s.col, "unknown node '" + s.atom + "'");
		if (k->arity != 0)
			throw InputError(source, s.line, s.col,
			                 "node '" + s.atom + "' takes " + inputs_text(k->arity) + "; write it as a list");
		out.push_back(Node{k->op, 0, uint16_t(k->index), 1, 0});
		return;
	}
	if (s.items.empty() || !s.items[0].is_atom())
		throw InputError(source, s.line, s.col, "expected a node name after '('");
	const std::string& sym = s.items[0].atom;
	const NodeKind* k = nullptr;
	size_t first = 1;
	if (scope.takes_param(sym) && s.items.size() > 1 && s.items[1].is_atom() &&
	    (k = scope.find(sym, s.items[1].atom)))
		first = 2;
	if (!k) k = scope.find(sym);
	if (!k) {
		std::string what = sym;
		if (scope.takes_param(sym) && s.items.size() > 1 && s.items[1].is_atom()) what += " " + s.items[1].atom;
		throw InputError(source, s.items[0].line, s.items[0].col, "unknown node '" + what + "'");
	}
	int given = int(s.items.size() - first);
	if (given != k->arity || k->arity == 0)
		throw InputError(source, s.line, s.col,
		                 "node '" + sym + "' takes " + inputs_text(k->arity) + ", got " + std::to_string(given));
	out.push_back(Node{k->op, uint8_t(k->arity), uint16_t(k->index), 1, 0});
	for (size_t c = first; c < s.items.size(); c++) body_into(scope, s.items[c], source, out, depth + 1);
}

struct Pending {
	const Sexp* form;
	std::string name;
	std::vector<std::string> args;
	const Sexp* body;
	int state = 0;  // 0 to do, 1 being defined, 2 done
};

// Every name of a pending definition the body refers to, with its place.
void references(const Sexp& s, const std::map<std::string, size_t>& names, const std::vector<std::string>& args,
                std::vector<std::pair<size_t, const Sexp*>>& out) {
	std::vector<const Sexp*> todo{&s};
	while (!todo.empty()) {
		const Sexp* x = todo.back();
		todo.pop_back();
		if (x->is_atom()) {
			if (std::find(args.begin(), args.end(), x->atom) != args.end()) continue;
			auto it = names.find(x->atom);
			if (it != names.end()) out.emplace_back(it->second, x);
			continue;
		}
		for (size_t i = x->items.size(); i-- > 0;) todo.push_back(&x->items[i]);
	}
}

}  // namespace

void define_nodes(NodeSet& set, const std::vector<Sexp>& forms, const std::string& source) {
	std::vector<Pending> pending;
	std::map<std::string, size_t> names;
	for (const Sexp& f : forms) {
		auto bad = [&](const Sexp& at, const std::string& msg) { return InputError(source, at.line, at.col, msg); };
		if (f.head() != "node") throw bad(f, "expected (node NAME (args ...) BODY)");
		if (f.items.size() < 3 || f.items.size() > 4) throw bad(f, "expected (node NAME (args ...) BODY)");
		const Sexp& name = f.items[1];
		if (!name.is_atom() || !valid_name(name.atom))
			throw bad(name, "a node's name is a word of letters, digits, '-', '_' and '.', starting with a letter");
		std::string why = name_taken(set, name.atom);
		if (!why.empty()) throw bad(name, "node '" + name.atom + "' " + why);
		if (names.count(name.atom)) {
			const Sexp& first = *pending[names[name.atom]].form;
			throw bad(name, "node '" + name.atom + "' is defined twice (first at line " + std::to_string(first.line) + ")");
		}
		Pending p{&f, name.atom, {}, &f.items.back()};
		if (f.items.size() == 4) {
			const Sexp& a = f.items[2];
			bool empty = a.is_list && a.items.empty();  // "()": no arguments
			if (!empty && a.head() != "args") throw bad(a, "expected (args NAME ...) or () before the body");
			for (size_t i = 1; i < a.items.size(); i++) {
				const Sexp& x = a.items[i];
				const Sexp* n = &x;
				if (x.is_list) {
					// (NAME TYPE): the toolkit has one type, number.
					if (x.items.size() != 2 || !x.items[0].is_atom() || !x.items[1].is_atom())
						throw bad(x, "an argument is NAME or (NAME number)");
					if (x.items[1].atom != "number")
						throw bad(x.items[1], "unknown type '" + x.items[1].atom + "': every node takes and gives numbers");
					n = &x.items[0];
				}
				if (!valid_name(n->atom)) throw bad(*n, "an argument's name is a word starting with a letter");
				if (std::find(p.args.begin(), p.args.end(), n->atom) != p.args.end())
					throw bad(*n, "argument '" + n->atom + "' given twice");
				p.args.push_back(n->atom);
			}
			if (int(p.args.size()) > kMaxDefinedArity)
				throw bad(a, "node '" + p.name + "' takes " + std::to_string(p.args.size()) + " inputs; at most " +
				                 std::to_string(kMaxDefinedArity));
		}
		names[p.name] = pending.size();
		pending.push_back(std::move(p));
	}
	// Each definition after those its body uses; a use of one still being
	// defined closes a cycle.
	std::vector<size_t> chain;
	auto define = [&](auto& self, size_t at) -> void {
		Pending& p = pending[at];
		p.state = 1;
		chain.push_back(at);
		std::vector<std::pair<size_t, const Sexp*>> refs;
		references(*p.body, names, p.args, refs);
		for (auto& [to, where] : refs) {
			if (pending[to].state == 2) continue;
			if (pending[to].state == 1) {
				std::string path;
				auto from = std::find(chain.begin(), chain.end(), to);
				for (auto c = from; c != chain.end(); ++c) path += pending[*c].name + " -> ";
				path += pending[to].name;
				throw InputError(source, where->line, where->col,
				                 to == at ? "node '" + p.name + "' uses itself: definitions cannot be recursive"
				                          : "cyclic definitions: " + path);
			}
			self(self, to);
		}
		NodeSet scope = set;
		for (size_t k = 0; k < p.args.size(); k++) scope.add_argument(p.args[k], int(k));
		Definition d;
		d.name = p.name;
		d.arity = int(p.args.size());
		d.origin = source + ":" + std::to_string(p.form->line) + ":" + std::to_string(p.form->col);
		body_into(scope, *p.body, source, d.body.nodes, 0);
		fix_sizes(d.body);
		set.add_definition(std::move(d));
		p.state = 2;
		chain.pop_back();
	};
	for (size_t i = 0; i < pending.size(); i++)
		if (pending[i].state == 0) define(define, i);
}

void load_node_file(NodeSet& set, const std::string& path) {
	define_nodes(set, parse_all(read_file(path), path), path);
}

// ---------------------------------------------------------------------------
// Plug-ins

void load_node_plugin(NodeSet& set, const std::string& path) {
	auto fail = [&](const std::string& msg) { return InputError(path, 0, 0, msg); };
	// Only a path names a plug-in: never a library search.
	std::string file = path.find('/') == std::string::npos ? "./" + path : path;
	// Handles stay open for the life of the process: trees hold the functions.
	void* handle = dlopen(file.c_str(), RTLD_NOW | RTLD_LOCAL);
	if (!handle) {
		const char* why = dlerror();
		throw fail(std::string("cannot load node plug-in: ") + (why ? why : "unknown reason"));
	}
	using Entry = const struct gp_node_plugin* (*)(void);
	Entry entry = reinterpret_cast<Entry>(dlsym(handle, "gp_node_plugin"));
	if (!entry) throw fail("not a node plug-in: it defines no gp_node_plugin() (see gp-nodes(7))");
	const struct gp_node_plugin* p = entry();
	if (!p) throw fail("node plug-in gave no description (gp_node_plugin() returned NULL)");
	if (p->abi != GP_NODE_ABI)
		throw fail("node plug-in built for node ABI " + std::to_string(p->abi) + "; this toolkit loads ABI " +
		           std::to_string(GP_NODE_ABI) + ": rebuild it against node-plugin.h");
	if (p->count < 0 || p->count > 10000 || (p->count > 0 && !p->kinds))
		throw fail("node plug-in describes " + std::to_string(p->count) + " kinds it does not give");
	std::vector<std::string> seen;
	for (int i = 0; i < p->count; i++) {
		const struct gp_node_kind& k = p->kinds[i];
		std::string name = k.name ? k.name : "";
		std::string which = "node plug-in kind " + std::to_string(i + 1);
		if (!valid_name(name)) throw fail(which + ": bad name '" + name + "'");
		which = "node plug-in kind '" + name + "'";
		if (std::find(seen.begin(), seen.end(), name) != seen.end()) throw fail(which + " is registered twice");
		std::string why = name_taken(set, name);
		if (!why.empty()) throw fail(which + " clashes with a name that " + why);
		if (k.arity < 0 || k.arity > kMaxDefinedArity)
			throw fail(which + " takes " + std::to_string(k.arity) + " inputs; from 0 to " +
			           std::to_string(kMaxDefinedArity));
		if (!k.eval) throw fail(which + " has no evaluation function");
		Definition d;
		d.name = name;
		d.arity = k.arity;
		d.fn = k.eval;
		d.origin = path;
		for (int s = 0; k.sensors && k.sensors[s]; s++) {
			if (s >= kMaxDefinedArity) throw fail(which + " reads more than " + std::to_string(kMaxDefinedArity) + " sensors");
			std::string sensor = k.sensors[s];
			size_t space = sensor.find(' ');
			std::string sym = sensor.substr(0, space), param = space == std::string::npos ? "" : sensor.substr(space + 1);
			const NodeKind* in = set.find(sym, param);
			if (!in || in->op != Op::Input) throw fail(which + " reads sensor '" + sensor + "', which this problem has not");
			d.sensors.push_back(in->index);
		}
		seen.push_back(name);
		set.add_definition(std::move(d));
	}
}

// ---------------------------------------------------------------------------

void complete_node_set(NodeSet& set, const Config& cfg, const std::vector<Sexp>& character_forms,
                       const std::string& character_path) {
	for (const std::string& p : cfg.paths("plugins")) load_node_plugin(set, p);
	if (!character_forms.empty()) define_nodes(set, character_forms, character_path);
	for (const std::string& p : cfg.paths("nodes")) load_node_file(set, p);
	const auto& switches = cfg.node_switches();
	const auto& places = cfg.switch_places();
	for (size_t i = 0; i < switches.size(); i++) {
		bool found = set.enable(switches[i].first, switches[i].second);
		if (!found && i < places.size() && !places[i].builtin) {
			const auto& at = places[i];
			std::string nearest = Config::nearest_key(switches[i].first);
			throw InputError(at.source, at.line, at.col,
			                 "unknown key '" + switches[i].first + "' (did you mean '" + nearest + "'?)");
		}
	}
	set.add_adfs(int(cfg.integer("adfs")), int(cfg.integer("adfArgs")), int(cfg.integer("adfNodeLimit")));
}

}  // namespace gp
