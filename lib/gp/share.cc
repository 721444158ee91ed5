// Common subexpression elimination for compiled trees (lib/gp/share.hpp).
//
// Three passes over the prefix array, none recursive:
//   1. bottom-up, each subtree's hash and cost; the subtrees that could be
//      shared go into a hash table, where an equal hash is confirmed by
//      comparing the two node ranges byte for byte (a Node has no padding,
//      so equal bytes are equal ops, indexes and constants' bits).  A tree
//      whose calls' subtrees are all different never gets here (see
//      worth_a_look): most trees of random individuals.
//   2. the Iflz branches as regions (the tree, or one branch: evaluated
//      whole or not at all), and for each repeated subtree, largest first,
//      where it is bound: each copy joins the outermost region enclosing it
//      in which another copy occurs outside any branch, and a region with
//      two or more copies binds them.  A bound copy's inside is computed
//      only once, so the copies inside the others no longer count.
//   3. the tree written out again, each region's lets at its start (the
//      smallest binding outermost, since a larger one may read it), each
//      bound copy a Local read.
#include "gp/share.hpp"

#include <algorithm>
#include <array>
#include <cstring>

namespace gp {

namespace {

// The work a node saves when not evaluated, in rough units of an add: sin,
// cos and fmod are calls of ~20-100 instructions; div has its guard.
int node_cost(Op op) {
	switch (op) {
	case Op::Sin:
	case Op::Cos:
	case Op::Fmod: return 16;
	case Op::Div:
	case Op::Iflz: return 2;
	default: return 1;
	}
}

// Only subtrees with a call in them (sin, cos, fmod) are shared: what a
// copy of arithmetic alone saves is a few instructions a step, less than
// finding it costs on trees that repeat nothing (pass 1 on every tree of
// every random individual), while a repeated call is found by comparing the
// few subtrees rooted at calls (worth_a_look).  A binding costs a store and
// each copy a read.
constexpr int kMinCost = 16;
constexpr int kMinSaving = 3;

constexpr uint64_t kMul = 0x9E3779B97F4A7C15ull;

inline uint64_t mix(uint64_t h, uint64_t x) {
	h = (h ^ x) * kMul;
	return h ^ (h >> 29);
}

struct Entry {
	uint64_t hash;
	uint32_t first;  // a node of the subtree (the last met, bottom-up)
	uint32_t count;
	uint32_t stamp;  // the table's use it belongs to; any other is empty
};

struct Binding {
	uint16_t slot;
	uint32_t rep;  // the copy whose nodes are the bound value
};

struct Task {
	uint32_t node;
	uint8_t kind;  // kCopy, kOpened (its region's lets written), kValue, kStore (node: the slot)
};
enum : uint8_t { kCopy, kOpened, kValue, kStore };

struct Scratch {
	std::vector<uint32_t> calls;
	std::vector<uint64_t> hash;
	std::vector<int32_t> cost;   // -1: not to be shared (or inside such)
	std::vector<int32_t> entry;  // its table entry, or -1
	std::vector<Entry> table;
	uint32_t stamp = 0;
	// Pass 2 and 3.
	std::vector<int32_t> cls, region, use;
	std::vector<uint32_t> region_parent, region_root, occ_start, occ, order;
	std::vector<uint8_t> covered;
	std::vector<std::vector<Binding>> bindings;
	std::vector<Task> tasks;
	std::vector<Node> out;
};

bool shareable(Op op) {
	switch (op) {
	case Op::Add: case Op::Sub: case Op::Mul: case Op::Div: case Op::Iflz: case Op::Sin: case Op::Cos:
	case Op::Max: case Op::Min: case Op::Fmod:
		return true;
	default: return false;  // Set, Osc (folded away), Call, Arg, Let, Store, Local, Native
	}
}

// Whether two subtrees rooted at calls are equal: a subtree worth sharing
// has a call in it, so each of its copies has one, and the subtrees rooted
// there repeat too.  Without one, nothing can be shared, and the tree costs
// one look at each node's op.
bool worth_a_look(const Tree& t, std::vector<uint32_t>& calls) {
	const Node* const nodes = t.nodes.data();
	const size_t n = t.size();
	// Every tree of every individual passes here, most with no call at all
	// (node sets without sin, cos, fmod or osc, as biped-feet's): first only
	// whether there is one, an or of a table's entry a node; then each
	// node's index written, and kept (k moved on) only when it is a call.
	// No branch on an op, four nodes a turn.
	static constexpr auto kIsCall = [] {
		std::array<uint8_t, 256> a{};
		a[size_t(Op::Sin)] = a[size_t(Op::Cos)] = a[size_t(Op::Fmod)] = 1;
		return a;
	}();
	uint8_t any = 0;
	size_t i = 0;
	for (; i + 4 <= n; i += 4)
		any |= kIsCall[uint8_t(nodes[i].op)] | kIsCall[uint8_t(nodes[i + 1].op)] |
		       kIsCall[uint8_t(nodes[i + 2].op)] | kIsCall[uint8_t(nodes[i + 3].op)];
	for (; i < n; i++) any |= kIsCall[uint8_t(nodes[i].op)];
	if (!any) return false;
	if (calls.size() < n + 4) calls.resize(std::max(n + 4, 2 * calls.size()));
	uint32_t* const at = calls.data();
	size_t k = 0;
	for (i = 0; i + 4 <= n; i += 4) {
		at[k] = uint32_t(i), k += kIsCall[uint8_t(nodes[i].op)];
		at[k] = uint32_t(i + 1), k += kIsCall[uint8_t(nodes[i + 1].op)];
		at[k] = uint32_t(i + 2), k += kIsCall[uint8_t(nodes[i + 2].op)];
		at[k] = uint32_t(i + 3), k += kIsCall[uint8_t(nodes[i + 3].op)];
	}
	for (; i < n; i++) at[k] = uint32_t(i), k += kIsCall[uint8_t(nodes[i].op)];
	for (size_t a = 0; a < k; a++) {
		const Node& x = nodes[at[a]];
		for (size_t b = a + 1; b < k; b++) {
			const Node& y = nodes[at[b]];
			if (x.size == y.size && std::memcmp(&x, &y, x.size * sizeof(Node)) == 0) return true;
		}
	}
	return false;
}

}  // namespace

bool share_subtrees(Tree& t) {
	const size_t n = t.size();
	if (n < 7 || t.side_effects || n >= (size_t(1) << 31)) return false;  // the least with a repeat worth it
	static thread_local Scratch s;
	if (!worth_a_look(t, s.calls)) return false;
	const Node* const nodes = t.nodes.data();
	if (s.hash.size() < n) s.hash.resize(2 * n), s.cost.resize(2 * n), s.entry.resize(2 * n);
	size_t cap = 16;
	while (cap < 2 * n) cap *= 2;
	if (s.table.size() < cap) s.table.assign(cap, Entry{0, 0, 0, 0}), s.stamp = 0;
	const size_t mask = cap - 1;
	const uint32_t stamp = ++s.stamp;
	Entry* const table = s.table.data();
	uint64_t* const hash = s.hash.data();
	int32_t* const cost = s.cost.data();
	int32_t* const entry = s.entry.data();
	bool repeats = false;

	// 1. Hashes and costs, children before parents.
	for (size_t i = n; i-- > 0;) {
		const Node& nd = nodes[i];
		entry[i] = -1;
		if (nd.op == Op::Const || nd.op == Op::Input) {
			uint64_t bits;
			std::memcpy(&bits, &nd.value, 8);
			hash[i] = mix(mix(uint64_t(nd.op) << 16 | nd.index, bits), 1);
			cost[i] = 0;
			continue;
		}
		if (!shareable(nd.op)) {
			hash[i] = 0, cost[i] = -1;
			continue;
		}
		uint64_t h = uint64_t(nd.op) << 8 | nd.arity;
		int32_t c = node_cost(nd.op);
		size_t child = i + 1;
		for (int k = 0; k < nd.arity; k++) {
			if (cost[child] < 0) c = -1;
			else if (c >= 0) c = std::min(c + cost[child], 1 << 20);
			h = mix(h, hash[child]);
			child += nodes[child].size;
		}
		hash[i] = h, cost[i] = c;
		if (c < kMinCost) continue;
		for (size_t slot = h & mask;; slot = (slot + 1) & mask) {
			Entry& e = table[slot];
			if (e.stamp != stamp) {
				e = Entry{h, uint32_t(i), 1, stamp};
				entry[i] = int32_t(slot);
				break;
			}
			if (e.hash == h && nodes[e.first].size == nd.size &&
			    std::memcmp(&nodes[e.first], &nd, nd.size * sizeof(Node)) == 0) {
				e.count++;
				entry[i] = int32_t(slot);
				repeats = true;
				break;
			}
		}
	}
	if (!repeats) return false;

	// 2. Classes (the repeated subtrees), regions, and where each is bound.
	s.cls.assign(n, -1);
	std::vector<uint32_t>& order = s.order;  // class -> its table entry, then sorted
	order.clear();
	for (size_t i = 0; i < n; i++) {
		if (entry[i] < 0) continue;
		Entry& e = table[entry[i]];
		if (e.count < 2) continue;
		if (e.stamp == stamp) {  // its first member met: number the class
			e.stamp = stamp - 1;  // (still no empty slot to anything probing: pass 1 is over)
			e.first = uint32_t(order.size());
			order.push_back(uint32_t(entry[i]));
		}
		s.cls[i] = int32_t(e.first);
	}
	const size_t classes = order.size();
	// Members of each class in prefix order.
	s.occ_start.assign(classes + 1, 0);
	for (size_t i = 0; i < n; i++)
		if (s.cls[i] >= 0) s.occ_start[size_t(s.cls[i]) + 1]++;
	for (size_t c = 0; c < classes; c++) s.occ_start[c + 1] += s.occ_start[c];
	s.occ.resize(s.occ_start[classes]);
	{
		std::vector<uint32_t> fill(s.occ_start.begin(), s.occ_start.end() - 1);
		for (size_t i = 0; i < n; i++)
			if (s.cls[i] >= 0) s.occ[fill[size_t(s.cls[i])]++] = uint32_t(i);
	}
	// Regions: 0 the whole tree; each Iflz branch its own, inside its Iflz's.
	s.region.assign(n, 0);
	s.region_parent.assign(1, 0);
	s.region_root.assign(1, 0);
	for (size_t i = 0; i < n; i++) {
		const Node& nd = nodes[i];
		size_t child = i + 1;
		for (int k = 0; k < nd.arity; k++) {
			if (nd.op == Op::Iflz && k > 0) {
				s.region[child] = int32_t(s.region_parent.size());
				s.region_parent.push_back(uint32_t(s.region[i]));
				s.region_root.push_back(uint32_t(child));
			} else {
				s.region[child] = s.region[i];
			}
			child += nodes[child].size;
		}
	}
	const size_t regions = s.region_root.size();
	if (s.bindings.size() < regions) s.bindings.resize(regions);
	for (size_t r = 0; r < regions; r++) s.bindings[r].clear();
	// Largest first: a bound copy's inside is then known before its parts are counted.
	std::vector<uint32_t> by_size(classes);
	for (size_t c = 0; c < classes; c++) by_size[c] = uint32_t(c);
	std::stable_sort(by_size.begin(), by_size.end(), [&](uint32_t a, uint32_t b) {
		return nodes[s.occ[s.occ_start[a]]].size > nodes[s.occ[s.occ_start[b]]].size;
	});
	s.covered.assign(n, 0);
	s.use.assign(n, -1);
	uint32_t next_slot = t.locals;
	bool any = false;
	std::vector<uint32_t> live, top, direct;
	for (uint32_t c : by_size) {
		live.clear(), direct.clear(), top.clear();
		for (size_t k = s.occ_start[c]; k < s.occ_start[c + 1]; k++) {
			const uint32_t j = s.occ[k];
			if (s.covered[j]) continue;
			live.push_back(j);
			direct.push_back(uint32_t(s.region[j]));
		}
		if (live.size() < 2) continue;
		const uint32_t size = nodes[live[0]].size;
		const int32_t saving = cost[live[0]];
		// Each copy's outermost enclosing region with a copy outside any branch.
		for (uint32_t j : live) {
			uint32_t q = uint32_t(s.region[j]), best = q;
			for (;;) {
				if (std::find(direct.begin(), direct.end(), q) != direct.end()) best = q;
				if (q == 0) break;
				q = s.region_parent[q];
			}
			top.push_back(best);
		}
		for (size_t a = 0; a < live.size(); a++) {
			if (s.use[live[a]] >= 0) continue;  // in a group already
			const uint32_t r = top[a];
			size_t members = 0;
			for (size_t b = a; b < live.size(); b++) members += top[b] == r;
			if (members < 2 || int64_t(members - 1) * saving < kMinSaving || next_slot >= 0xFFFF) continue;
			uint32_t rep = 0;
			for (size_t b = a; b < live.size(); b++)
				if (top[b] == r && uint32_t(s.region[live[b]]) == r) {
					rep = live[b];
					break;
				}
			const uint16_t slot = uint16_t(next_slot++);
			s.bindings[r].push_back(Binding{slot, rep});
			for (size_t b = a; b < live.size(); b++) {
				if (top[b] != r) continue;
				const uint32_t j = live[b];
				s.use[j] = slot;
				if (j != rep) std::memset(&s.covered[j + 1], 1, size - 1);
			}
			any = true;
		}
	}
	if (!any) return false;

	// 3. The tree again, with the lets and the reads.
	std::vector<Node>& out = s.out;
	out.clear();
	out.reserve(n + 2 * (next_slot - t.locals));
	std::vector<Task>& tasks = s.tasks;
	tasks.clear();
	tasks.push_back(Task{0, kCopy});
	uint32_t children[256];
	while (!tasks.empty()) {
		const Task task = tasks.back();
		tasks.pop_back();
		const uint32_t j = task.node;
		if (task.kind == kStore) {
			out.push_back(Node{Op::Store, 1, uint16_t(j), 0, 0});
			continue;
		}
		// A region's lets first; then a bound copy (the binding's own one
		// too: its value is the let's) is a read.
		const size_t r = size_t(s.region[j]);
		if (task.kind == kCopy && s.region_root[r] == j && !s.bindings[r].empty()) {
			const std::vector<Binding>& b = s.bindings[r];
			for (size_t k = 0; k < b.size(); k++) out.push_back(Node{Op::Let, 2, 0, 0, 0});
			for (size_t k = b.size(); k-- > 0;) {
				tasks.push_back(Task{b[k].rep, kValue});
				tasks.push_back(Task{b[k].slot, kStore});
			}
			tasks.push_back(Task{j, kOpened});
			continue;
		}
		if (task.kind != kValue && s.use[j] >= 0) {
			out.push_back(Node{Op::Local, 0, uint16_t(s.use[j]), 1, 0});
			continue;
		}
		const Node& nd = nodes[j];
		out.push_back(nd);
		uint32_t child = j + 1;
		for (int k = 0; k < nd.arity; k++) children[k] = child, child += nodes[child].size;
		for (int k = nd.arity; k-- > 0;) tasks.push_back(Task{children[k], kCopy});
	}
	t.nodes.assign(out.begin(), out.end());
	fix_sizes(t);
	return true;
}

}  // namespace gp
