#include "gp/ops.hpp"

#include <algorithm>
#include <cstring>

namespace gp {

namespace {

// Appends a random subtree of at most `budget` nodes to out, in prefix
// order.  With force_function the root is a function (when one fits).
void grow_into(std::vector<Node>& out, const NodeSet& set, Rng& rng, int budget, bool force_function) {
	auto funcs = set.functions();
	auto terms = set.terminals();
	int used = 0, pending = 1;
	bool first = true;
	std::vector<const NodeKind*> fitting;
	while (pending > 0) {
		fitting.clear();
		for (const NodeKind* f : funcs)
			if (used + pending + f->arity <= budget) fitting.push_back(f);
		const NodeKind* k;
		size_t choices = fitting.size() + (first && force_function && !fitting.empty() ? 0 : terms.size());
		size_t pick = rng.below(choices);
		k = pick < fitting.size() ? fitting[pick] : terms[pick - fitting.size()];
		out.push_back(set.make(*k, rng));
		used++;
		pending += k->arity - 1;
		first = false;
	}
}

// Index of a random node: a function with probability 0.9 when there is one
// (Koza's bias, so crossover moves more than single leaves).
size_t pick_point(const Tree& t, Rng& rng, bool bias) {
	size_t n = t.size();
	if (!bias || n == 1) return rng.below(n);
	size_t funcs = 0;
	for (const Node& x : t.nodes) funcs += x.arity > 0;
	bool want_function = funcs > 0 && rng.chance(0.9);
	size_t count = want_function ? funcs : n - funcs;
	size_t k = rng.below(count);
	for (size_t i = 0; i < n; i++)
		if ((t.nodes[i].arity > 0) == want_function && k-- == 0) return i;
	return 0;
}

// Like pick_point, among the nodes whose subtree size is in [lo, hi];
// false when there is none.
bool pick_fitting_point(const Tree& t, Rng& rng, long lo, long hi, size_t* at) {
	auto fits = [&](const Node& x) { return long(x.size) >= lo && long(x.size) <= hi; };
	size_t funcs = 0, leaves = 0;
	for (const Node& x : t.nodes)
		if (fits(x)) (x.arity > 0 ? funcs : leaves)++;
	if (funcs + leaves == 0) return false;
	bool want_function = funcs > 0 && (leaves == 0 || rng.chance(0.9));
	size_t k = rng.below(want_function ? funcs : leaves);
	for (size_t i = 0; i < t.size(); i++)
		if (fits(t.nodes[i]) && (t.nodes[i].arity > 0) == want_function && k-- == 0) return *at = i, true;
	return false;
}

// The side effects and local slots of t's nodes, as fix_sizes finds them.
void note_effects(Tree& t) {
	bool side_effects = false;
	uint16_t locals = 0;
	for (const Node& n : t.nodes) {
		side_effects |= n.op == Op::Set;
		if (n.op == Op::Store && n.index >= locals) locals = uint16_t(n.index + 1);
	}
	t.side_effects = side_effects;
	t.locals = locals;
}

// Adds delta to the size of every ancestor of node i (each the child whose
// range holds i, from the root).
void resize_ancestors(Node* nodes, size_t i, int64_t delta) {
	for (size_t j = 0; j < i;) {
		nodes[j].size = uint32_t(int64_t(nodes[j].size) + delta);
		size_t k = j + 1;
		while (k < i && k + nodes[k].size <= i) k += nodes[k].size;
		j = k;
	}
}

// Replaces the subtree at i with `with` (which is not a part of t), in
// place: the nodes after it move by the difference.
void splice(Tree& t, size_t i, const Node* with, size_t with_size) {
	const size_t old = t.nodes[i].size, n = t.size(), tail = n - i - old;
	if (with_size > old) {
		t.nodes.resize(n - old + with_size);
		std::memmove(t.nodes.data() + i + with_size, t.nodes.data() + i + old, tail * sizeof(Node));
	} else if (with_size < old) {
		std::memmove(t.nodes.data() + i + with_size, t.nodes.data() + i + old, tail * sizeof(Node));
		t.nodes.resize(n - old + with_size);
	}
	std::memcpy(t.nodes.data() + i, with, with_size * sizeof(Node));
	// Only the new subtree and the nodes above it change size: the
	// subtree's sizes from its arities (as fix_sizes makes them), its
	// ancestors' by the difference, every other node's as it was.  A
	// subtree that is not one whole tree is left to fix_sizes, which
	// refuses it as it always has.
	Node* const nodes = t.nodes.data();
	static thread_local std::vector<uint32_t> stack_buffer;
	if (stack_buffer.size() < with_size) stack_buffer.resize(std::max<size_t>(with_size, 2 * stack_buffer.size()));
	uint32_t* const stack = stack_buffer.data();
	size_t depth = 0;
	for (size_t k = i + with_size; k-- > i;) {
		Node& n = nodes[k];
		if (depth < n.arity) return fix_sizes(t);
		uint32_t size = 1;
		for (int c = 0; c < n.arity; c++) size += stack[--depth];
		n.size = size;
		stack[depth++] = size;
	}
	if (depth != 1) return fix_sizes(t);
	resize_ancestors(nodes, i, int64_t(with_size) - int64_t(old));
	note_effects(t);
}

// Into out: a with its subtree at pa replaced by b's subtree at pb, both
// whole subtrees of trees whose sizes are right, so the moved nodes keep
// their sizes and only pa's ancestors change.
void cross_into(const Tree& a, size_t pa, const Tree& b, size_t pb, Tree& out) {
	const size_t sa = a.nodes[pa].size, sb = b.nodes[pb].size;
	std::vector<Node>& to = out.nodes;
	to.clear();
	to.reserve(a.size() - sa + sb);
	to.insert(to.end(), a.nodes.begin(), a.nodes.begin() + long(pa));
	to.insert(to.end(), b.nodes.begin() + long(pb), b.nodes.begin() + long(pb + sb));
	to.insert(to.end(), a.nodes.begin() + long(pa + sa), a.nodes.end());
	resize_ancestors(to.data(), pa, int64_t(sb) - int64_t(sa));
	// Its nodes are some of a's and b's: no Set or Store node when they
	// have none (a tree not known to have none is looked through).
	if (a.side_effects || b.side_effects || a.locals || b.locals) {
		note_effects(out);
	} else {
		out.side_effects = false;
		out.locals = 0;
	}
}

template <class Pred>
bool pick_matching(const Tree& t, Rng& rng, Pred pred, size_t* at) {
	size_t count = 0;
	for (const Node& n : t.nodes) count += pred(n);
	if (count == 0) return false;
	size_t k = rng.below(count);
	for (size_t i = 0; i < t.size(); i++)
		if (pred(t.nodes[i]) && k-- == 0) return *at = i, true;
	return false;
}

// Replaces a terminal with a grown branch of at most `budget` nodes, or of
// a budget drawn up to what the limit leaves when budget is 0.
bool grow_branch(Tree& t, const NodeSet& set, Rng& rng, int limit, bool fill) {
	size_t at;
	if (!pick_matching(t, rng, [](const Node& n) { return n.arity == 0; }, &at)) return false;
	int room = limit - int(t.size()) + 1, least = 1 + set.min_function_arity();
	if (room < least || set.functions().empty()) return false;
	// A mutation draws its branch's size, so it does not always fill the
	// tree up to the limit; "full" does fill it.
	int budget = fill ? room : least + int(rng.below(uint64_t(room - least + 1)));
	std::vector<Node> branch;
	grow_into(branch, set, rng, budget, true);
	splice(t, at, branch.data(), branch.size());
	return true;
}

bool shrink_mutation(Tree& t, const NodeSet& set, Rng& rng) {
	size_t at;
	auto terms = set.terminals();
	if (terms.empty() || !pick_matching(t, rng, [](const Node& n) { return n.arity > 0; }, &at)) return false;
	Node leaf = set.make(*terms[rng.below(terms.size())], rng);
	splice(t, at, &leaf, 1);
	return true;
}

bool switch_mutation(Tree& t, Rng& rng) {
	// Two disjoint subtrees trade places.
	for (int attempt = 0; attempt < 10; attempt++) {
		size_t a = rng.below(t.size()), b = rng.below(t.size());
		if (a > b) std::swap(a, b);
		if (a == b || b < a + t.nodes[a].size) continue;  // same, or b inside a
		size_t sa = t.nodes[a].size, sb = t.nodes[b].size;
		std::vector<Node> out;
		out.reserve(t.size());
		out.insert(out.end(), t.nodes.begin(), t.nodes.begin() + a);
		out.insert(out.end(), t.nodes.begin() + b, t.nodes.begin() + b + sb);
		out.insert(out.end(), t.nodes.begin() + a + sa, t.nodes.begin() + b);
		out.insert(out.end(), t.nodes.begin() + a, t.nodes.begin() + a + sa);
		out.insert(out.end(), t.nodes.begin() + b + sb, t.nodes.end());
		t.nodes.swap(out);
		fix_sizes(t);
		return true;
	}
	return false;
}

bool cycle_mutation(Tree& t, const NodeSet& set, Rng& rng) {
	size_t at = rng.below(t.size());
	Node& n = t.nodes[at];
	std::vector<const NodeKind*> same;
	const NodeKind* now = set.kind_of(n);
	for (const NodeKind& k : set.kinds())
		if (k.enabled && k.arity == n.arity && (&k != now || k.op == Op::Const)) same.push_back(&k);
	if (same.empty()) return false;
	Node fresh = set.make(*same[rng.below(same.size())], rng);
	n = fresh;
	fix_sizes(t);  // also notes a Set node that was not there before
	return true;
}

}  // namespace

Tree grow_tree(const NodeSet& set, Rng& rng, int limit) {
	Tree t;
	grow_into(t.nodes, set, rng, std::max(limit, 1), false);
	fix_sizes(t);
	return t;
}

Tree full_tree(const NodeSet& set, Rng& rng, int limit) {
	Tree t = grow_tree(set, rng, limit);
	int min_arity = set.min_function_arity();
	if (min_arity == 0) return t;
	// Each pass replaces one terminal, so this ends within `limit` passes.
	while (int(t.size()) + min_arity <= limit) {
		if (!grow_branch(t, set, rng, limit, true)) break;
	}
	return t;
}

namespace {

// The points subtree crossover of a and b exchanges: false when no fitting
// pair is found.
bool crossover_points(const Tree& a, const Tree& b, Rng& rng, int limit, size_t* pa, size_t* pb) {
	// The point in b is drawn among the subtrees that fit both ways, so trees
	// at the limit still recombine (they need subtrees of equal size).
	for (int attempt = 0; attempt < 10; attempt++) {
		*pa = pick_point(a, rng, true);
		long sa = long(a.nodes[*pa].size);
		long lo = long(b.size()) + sa - limit, hi = long(limit) - long(a.size()) + sa;
		if (pick_fitting_point(b, rng, lo, hi, pb)) return true;
	}
	return false;
}

}  // namespace

bool crossover(Tree& a, Tree& b, Rng& rng, int limit) {
	size_t pa, pb;
	if (!crossover_points(a, b, rng, limit, &pa, &pb)) return false;
	Tree ca, cb;
	cross_into(a, pa, b, pb, ca);
	cross_into(b, pb, a, pa, cb);
	a.nodes.swap(ca.nodes), a.side_effects = ca.side_effects, a.locals = ca.locals;
	b.nodes.swap(cb.nodes), b.side_effects = cb.side_effects, b.locals = cb.locals;
	return true;
}

const char* mutation_name(Mutation m) {
	switch (m) {
	case Mutation::Grow: return "grow";
	case Mutation::Shrink: return "shrink";
	case Mutation::Switch: return "switch";
	case Mutation::Cycle: return "cycle";
	}
	return "?";
}

bool mutate(Tree& t, Mutation m, const NodeSet& set, Rng& rng, int limit) {
	switch (m) {
	case Mutation::Grow: return grow_branch(t, set, rng, limit, false);
	case Mutation::Shrink: return shrink_mutation(t, set, rng);
	case Mutation::Switch: return switch_mutation(t, rng);
	case Mutation::Cycle: return cycle_mutation(t, set, rng);
	}
	return false;
}

bool mutate_any(Tree& t, const NodeSet& set, Rng& rng, int limit, Mutation* used) {
	Mutation order[4] = {Mutation::Grow, Mutation::Shrink, Mutation::Switch, Mutation::Cycle};
	for (int i = 3; i > 0; i--) std::swap(order[i], order[rng.below(i + 1)]);
	for (Mutation m : order)
		if (mutate(t, m, set, rng, limit)) return *used = m, true;
	return false;
}

namespace {

// A branch two individuals can cross: a controller of a's (ia) and b's of
// the same name (ib), or the same ADF body of each, with its node limit.
struct SharedBranch {
	bool adf;
	size_t ia, ib;
	int limit;
};

// Branch-typed crossover's choices, in the order it draws from: a
// controller crosses only with the other's controller of the same name, an
// ADF's body only with the same ADF's, so no crossover splits an ADF (a
// call moves whole, as one node).  Room kept from call to call.
const std::vector<SharedBranch>& shared_branches(const Individual& a, const Individual& b, int limit,
                                                 const NodeSet& set) {
	static thread_local std::vector<SharedBranch> shared;
	shared.clear();
	for (size_t i = 0; i < a.controllers.size(); i++)
		if (const Controller* c = b.controller(a.controllers[i].name))
			shared.push_back({false, i, size_t(c - b.controllers.data()), limit});
	if (set.adf_count() > 0)
		for (size_t k = 0; k < a.adfs.size() && k < b.adfs.size(); k++) shared.push_back({true, k, k, set.adf_limit()});
	return shared;
}

template <class Ind>
auto& branch(Ind& ind, bool adf, size_t i) {
	return (adf ? ind.adfs : ind.controllers)[i];
}

}  // namespace

bool crossover_individuals(Individual& a, Individual& b, Rng& rng, int limit, const NodeSet& set) {
	const std::vector<SharedBranch>& shared = shared_branches(a, b, limit, set);
	if (shared.empty()) return false;
	a.ctl_text.clear(), b.ctl_text.clear();
	const SharedBranch& pick = shared[rng.below(shared.size())];
	return crossover(branch(a, pick.adf, pick.ia).tree, branch(b, pick.adf, pick.ib).tree, rng, pick.limit);
}

bool crossover_children(const Individual& a, const Individual& b, Rng& rng, int limit, const NodeSet& set,
                        Individual& ca, Individual& cb) {
	// The draws of crossover_individuals, in its order.
	const std::vector<SharedBranch>& shared = shared_branches(a, b, limit, set);
	const SharedBranch* pick = nullptr;
	size_t pa = 0, pb = 0;
	bool crossed = false;
	if (!shared.empty()) {
		pick = &shared[rng.below(shared.size())];
		crossed = crossover_points(branch(a, pick->adf, pick->ia).tree, branch(b, pick->adf, pick->ib).tree, rng,
		                           pick->limit, &pa, &pb);
	}
	// Every branch copied but the two crossed, which are made from their
	// parents' ranges directly.
	auto copy = [](const Controllers& from, Controllers& to, const Controller* skip) {
		to.resize(from.size());
		for (size_t i = 0; i < from.size(); i++) {
			to[i].name = from[i].name;
			if (&from[i] != skip) to[i].tree = from[i].tree;
		}
	};
	const Controller *xa = nullptr, *xb = nullptr;
	if (crossed) xa = &branch(a, pick->adf, pick->ia), xb = &branch(b, pick->adf, pick->ib);
	copy(a.controllers, ca.controllers, xa), copy(a.adfs, ca.adfs, xa);
	copy(b.controllers, cb.controllers, xb), copy(b.adfs, cb.adfs, xb);
	// The text as read stays only where crossover_individuals keeps it.
	ca.ctl_text = shared.empty() ? a.ctl_text : std::string();
	cb.ctl_text = shared.empty() ? b.ctl_text : std::string();
	if (!crossed) return false;
	cross_into(xa->tree, pa, xb->tree, pb, branch(ca, pick->adf, pick->ia).tree);
	cross_into(xb->tree, pb, xa->tree, pa, branch(cb, pick->adf, pick->ib).tree);
	return true;
}

bool mutate_individual(Individual& ind, const NodeSet& set, Rng& rng, int limit, std::string* op) {
	size_t branches = ind.controllers.size() + (set.adf_count() > 0 ? ind.adfs.size() : 0);
	if (branches == 0) return false;
	ind.ctl_text.clear();
	size_t k = rng.below(branches);
	Mutation m;
	if (k < ind.controllers.size()) {
		if (!mutate_any(ind.controllers[k].tree, set, rng, limit, &m)) return false;
	} else {
		if (!mutate_any(ind.adfs[k - ind.controllers.size()].tree, set.adf_scope(), rng, set.adf_limit(), &m)) return false;
	}
	*op = mutation_name(m);
	return true;
}

bool perturb_constants(Individual& ind, Rng& rng, double dev, size_t most) {
	// The constants in the order the record writes them: controllers, then
	// ADF bodies, each in prefix order.
	std::vector<double*> consts;
	for (Controllers* branches : {&ind.controllers, &ind.adfs})
		for (Controller& c : *branches)
			for (Node& n : c.tree.nodes)
				if (n.op == Op::Const) consts.push_back(&n.value);
	if (consts.empty()) return false;
	ind.ctl_text.clear();  // the trees change: the text as read is stale
	if (most == 0) {
		for (double* c : consts) *c += rng.normal(0, dev);
		return true;
	}
	// Like a hill climb on constants: a few coordinates at a time.
	size_t k = 1 + rng.below(std::min<size_t>(most, consts.size()));
	for (size_t i = 0; i < k; i++) {
		// A partial shuffle: the first k are k distinct constants.
		size_t j = i + rng.below(consts.size() - i);
		std::swap(consts[i], consts[j]);
		*consts[i] += rng.normal(0, dev);
	}
	return true;
}

Tree clocked_tree(const NodeSet& set, Rng& rng, int limit, bool full) {
	const NodeKind *iflz = nullptr, *osc = nullptr, *constant = nullptr;
	std::vector<const NodeKind*> cycles;
	for (const NodeKind& k : set.kinds()) {
		if (!k.enabled) continue;
		if (k.op == Op::Iflz) iflz = &k;
		if (k.op == Op::Osc && !osc) osc = &k;
		if (k.op == Op::Const && !constant) constant = &k;
		if (k.op == Op::Input && k.symbol == "cycle") cycles.push_back(&k);
	}
	// The clock: one of the gait clock's terminals, else an oscillator of
	// constant period and phase.
	std::vector<Node> clock;
	if (!cycles.empty()) {
		clock.push_back(set.make(*cycles[rng.below(cycles.size())], rng));
	} else if (osc && constant) {
		clock.push_back(set.make(*osc, rng));
		clock.push_back(set.make(*constant, rng));
		clock.push_back(set.make(*constant, rng));
	}
	int branch = (limit - 1 - int(clock.size())) / 2;
	if (!iflz || clock.empty() || branch < 1) return full ? full_tree(set, rng, limit) : grow_tree(set, rng, limit);
	Tree t;
	t.nodes.push_back(set.make(*iflz, rng));
	t.nodes.insert(t.nodes.end(), clock.begin(), clock.end());
	for (int k = 0; k < 2; k++) {
		Tree b = full ? full_tree(set, rng, branch) : grow_tree(set, rng, branch);
		t.nodes.insert(t.nodes.end(), b.nodes.begin(), b.nodes.end());
	}
	fix_sizes(t);
	return t;
}

Individual random_individual(const NodeSet& set, const std::vector<std::string>& controllers, Rng& rng, int limit,
                             bool full, double clocked) {
	Individual ind;
	ind.op = full ? "init-full" : "init-grow";
	for (const std::string& name : controllers) {
		// Drawn only when asked for, so other configs draw as before.
		if (clocked > 0 && rng.chance(clocked))
			ind.controllers.push_back(Controller{name, clocked_tree(set, rng, limit, full)});
		else
			ind.controllers.push_back(Controller{name, full ? full_tree(set, rng, limit) : grow_tree(set, rng, limit)});
	}
	// The ADF bodies after the controllers, each within adfNodeLimit, the
	// same way (a config without ADFs draws exactly as before).
	for (int k = 0; k < set.adf_count(); k++) {
		const NodeSet& scope = set.adf_scope();
		ind.adfs.push_back(Controller{NodeSet::adf_name(k), full ? full_tree(scope, rng, set.adf_limit())
		                                                        : grow_tree(scope, rng, set.adf_limit())});
	}
	return ind;
}

}  // namespace gp
