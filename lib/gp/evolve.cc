#include "gp/evolve.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <map>
#include <stdexcept>

#include "gp/ops.hpp"
#include "gp/rng.hpp"
#include "gp/records.hpp"

namespace gp {

namespace {

int node_limit(const Config& cfg) {
	long n = cfg.integer("nodeLimit");
	if (n < 3) throw std::runtime_error("nodeLimit must be at least 3");
	return int(n);
}

// Counts of each operator for n individuals; crossover counts are even.
void split_counts(long n, double recombination, double mutation, long* n_cross, long* n_mut) {
	if (recombination < 0 || mutation < 0 || recombination + mutation > 1 + 1e-12)
		throw std::runtime_error("recombination and mutation fractions must be non-negative and sum to at most 1");
	*n_cross = long(std::floor(n * recombination + 1e-9)) / 2 * 2;
	*n_mut = std::min(n - *n_cross, long(std::llround(n * mutation)));
}

// A child of PARENT, the INDEX-th of generation GEN: its own id, the parent
// named, not yet scored; with_trees, the parent's trees (and their text),
// else none (crossover_children makes them).
Individual offspring(const Individual& parent, int gen, long index, bool with_trees = true) {
	Individual child;
	child.id = make_id(gen, index);
	child.gen = gen;
	child.group = parent.group;
	child.op = parent.op;
	child.parents = {parent.id};
	child.scored = false;
	child.fitness = parent.fitness;
	child.steps = parent.steps;
	child.failed = parent.failed;
	if (with_trees) {
		child.controllers = parent.controllers;
		child.adfs = parent.adfs;
		child.ctl_text = parent.ctl_text;
	}
	child.line = parent.line;
	child.col = parent.col;
	return child;
}

// Makes children [first, first + count) of `out` from `parents` (one
// group's), child i of the group using the operator its index falls in.
void breed_group(const std::vector<const Individual*>& parents, const Problem& p, const Config& cfg, int gen,
                 long first_index, const std::function<void(Individual&&)>& emit) {
	uint64_t seed = uint64_t(cfg.integer("seed"));
	int limit = node_limit(cfg);
	long n = long(parents.size());
	// The first `elite` parents are the group's best (see tournament_select):
	// their children are plain copies, the rest are bred as usual.
	long elite = std::min(n, std::max(0L, cfg.integer("elitism")));
	// Climbing: after the elite, children that are the elite again with a
	// few constants moved (a hill climb on the best's constants, one elite
	// after another); none unless climbFraction is set, so older configs
	// breed as before.  The other fractions share out the rest.
	long n_climb = elite > 0 ? std::min(n - elite, long(std::llround(double(n - elite) * cfg.number("climbFraction")))) : 0;
	double const_dev = cfg.number("constMutationDeviation");
	long bred = n - elite - n_climb;
	long n_cross, n_mut;
	split_counts(bred, cfg.number("recombinationFraction"), cfg.number("mutationFraction"), &n_cross, &n_mut);
	// After the mutants, the children whose constants alone change (none
	// unless constMutationFraction is set, so older configs breed as before).
	long n_const = std::min(bred - n_cross - n_mut, long(std::llround(double(bred) * cfg.number("constMutationFraction"))));
	for (long k = 0; k < elite; k++) {
		Individual child = offspring(*parents[k], gen, first_index + k);
		child.op = "elite";
		emit(std::move(child));
	}
	for (long k = 0; k < n_climb; k++) {
		Individual child = offspring(*parents[k % elite], gen, first_index + elite + k);
		Rng rng(seed, gen, child.id, "climb");
		child.op = perturb_constants(child, rng, const_dev) ? "climb" : "copy";
		emit(std::move(child));
	}
	first_index += elite + n_climb;
	elite += n_climb;  // the climbers take the places of as many winners
	for (long i = 0; i < bred; i++) {
		if (i < n_cross && i % 2 == 1) continue;  // made with its partner
		if (i < n_cross) {
			const Individual &a = *parents[elite + i], &b = *parents[elite + i + 1];
			Individual child = offspring(a, gen, first_index + i, false);
			Individual other = offspring(b, gen, first_index + i + 1, false);
			Rng rng(seed, gen, child.id, "crossover");
			// When no pair of points fits, both are copies, and say so.
			bool crossed = crossover_children(a, b, rng, limit, p.nodes(), child, other);
			child.op = other.op = crossed ? "crossover" : "copy";
			if (crossed) child.parents.push_back(parents[elite + i + 1]->id);
			if (crossed) other.parents.push_back(parents[elite + i]->id);
			emit(std::move(child));
			emit(std::move(other));
			continue;
		}
		Individual child = offspring(*parents[elite + i], gen, first_index + i);
		if (i < n_cross + n_mut) {
			Rng rng(seed, gen, child.id, "mutation");
			if (!mutate_individual(child, p.nodes(), rng, limit, &child.op)) child.op = "copy";
		} else if (i < n_cross + n_mut + n_const) {
			Rng rng(seed, gen, child.id, "constant");
			child.op = perturb_constants(child, rng, const_dev) ? "constant" : "copy";
		} else {
			child.op = "copy";
		}
		emit(std::move(child));
	}
}

}  // namespace

std::vector<Individual> ranked(std::vector<Individual> pop) {
	std::sort(pop.begin(), pop.end(), fitter);
	return pop;
}

std::vector<Individual> seed_records(const Problem& p, const Config& cfg) {
	if (!(cfg.number("initSeedFraction") > 0)) return {};
	std::string name = cfg.str("initSeed");
	std::string path = find_seed_file(name, cfg.base_dir());
	if (path.empty())
		throw cfg.error_at("initSeed", "no seed records '" + name + "': not a regular file, nor a name in " +
		                                   share_dir() + "/blends");
	auto seeds = read_records(path, p, cfg, false);
	if (seeds.empty()) throw InputError(path, 1, 1, "no records to seed generation 1 with");
	return seeds;
}

std::vector<Individual> init_population(const Problem& p, const Config& cfg, const std::vector<Individual>* samples,
                                        const std::vector<Individual>* seeds) {
	long n = cfg.integer("population");
	if (n < 1) throw std::runtime_error("population must be at least 1");
	int limit = node_limit(cfg);
	uint64_t seed = uint64_t(cfg.integer("seed"));
	long groups = cfg.str("evolutionType") == "multiGroup" ? std::max(1L, cfg.integer("numGroups")) : 1;
	if (p.nodes().terminals().empty()) throw std::runtime_error("every terminal node is switched off");
	auto names = p.controller_names();

	// The seeded part comes first; none without seeds, so other configs
	// start as before.
	long n_seed = 0;
	if (seeds && !seeds->empty())
		n_seed = std::min(n, long(std::llround(double(n) * cfg.number("initSeedFraction"))));
	size_t seed_moves = size_t(cfg.integer("initSeedConstants"));
	double seed_dev = cfg.number("constMutationDeviation");
	long n_cross = 0, n_mut = 0;
	if (samples && !samples->empty())
		split_counts(n - n_seed, cfg.number("initRecombinationFraction"), cfg.number("initMutationFraction"), &n_cross,
		             &n_mut);
	long n_random = n - n_seed - n_cross - n_mut;
	long half = (n_random + 1) / 2;  // grown ones; the others are full
	// The part of the random controllers rooted at a clock switch.
	double clocked = cfg.number("initClockFraction");

	std::vector<Individual> pop;
	pop.reserve(n);
	for (long k = 0; k < n; k++) {
		std::string id = make_id(1, k);
		Individual ind;
		if (k < n_seed) {
			const Individual& a = (*seeds)[size_t(k) % seeds->size()];
			ind = a;
			ind.parents = {a.id};
			ind.op = "seed";
			if (size_t(k) >= seeds->size()) {
				Rng rng(seed, 1, id, "seed");
				if (perturb_constants(ind, rng, seed_dev, seed_moves)) ind.op = "climb";
			}
			ind.id = id;
			ind.gen = 1;
			ind.group = int(k % groups);
			ind.scored = false;
			ind.failed = false;
			ind.steps = -1;
			ind.terms.clear();
			ind.extra.clear();
			pop.push_back(std::move(ind));
			continue;
		}
		Rng rng(seed, 1, id, "init");
		long j = k - n_seed;  // the index among the others
		if (j < n_cross) {
			const Individual& a = (*samples)[rng.below(samples->size())];
			const Individual& b = (*samples)[rng.below(samples->size())];
			Individual other = b;
			ind = a;
			bool crossed = crossover_individuals(ind, other, rng, limit, p.nodes());
			ind.op = crossed ? "crossover" : "copy";
			ind.parents = {a.id};
			if (crossed) ind.parents.push_back(b.id);
		} else if (j < n_cross + n_mut) {
			const Individual& a = (*samples)[rng.below(samples->size())];
			ind = a;
			if (!mutate_individual(ind, p.nodes(), rng, limit, &ind.op)) ind.op = "copy";
			ind.parents = {a.id};
		} else {
			// Ramped: node limits spread evenly from 3 to nodeLimit, the
			// same ramp for the grown half and the full half.
			long r = j - n_cross - n_mut;
			bool full = r % 2 == 1;
			long slot = r / 2, slots = full ? n_random - half : half;
			int l = slots > 1 ? int(3 + std::llround(double(limit - 3) * slot / double(slots - 1))) : limit;
			ind = random_individual(p.nodes(), names, rng, l, full, clocked);
		}
		ind.id = id;
		ind.gen = 1;
		ind.group = int(k % groups);
		ind.scored = false;
		ind.terms.clear();
		ind.extra.clear();
		pop.push_back(std::move(ind));
	}
	return pop;
}

std::vector<Individual> tournament_select(const std::vector<Individual>& scored, const Config& cfg, int next_gen) {
	std::vector<Individual> out;
	out.reserve(scored.size());
	for (const Individual* w : tournament_winners(scored, cfg, next_gen)) out.push_back(*w);
	return out;
}

std::vector<size_t> best_first(const std::vector<Individual>& pop) {
	// fitter on keys laid out side by side: the fitness, then the id's
	// first 16 bytes big-endian (zero after its end, so a shorter id that
	// begins another comes first, as in string order), the whole id only
	// where those are the same, and last the index (ids repeat only in
	// input a reader refuses).
	struct Key {
		double fitness;
		bool nan;
		uint64_t id0, id1;
		size_t k;
	};
	auto be = [](const std::string& id, size_t from) {
		unsigned char b[8] = {0, 0, 0, 0, 0, 0, 0, 0};
		if (from < id.size()) std::memcpy(b, id.data() + from, std::min<size_t>(8, id.size() - from));
		uint64_t v = 0;
		for (unsigned char c : b) v = v << 8 | c;
		return v;
	};
	std::vector<Key> keys(pop.size());
	for (size_t k = 0; k < pop.size(); k++) {
		const Individual& ind = pop[k];
		keys[k] = {ind.fitness, std::isnan(ind.fitness), be(ind.id, 0), be(ind.id, 8), k};
	}
	std::sort(keys.begin(), keys.end(), [&](const Key& a, const Key& b) {
		if (a.fitness > b.fitness) return true;
		if (a.fitness < b.fitness) return false;
		if (a.nan != b.nan) return b.nan;
		if (a.id0 != b.id0) return a.id0 < b.id0;
		if (a.id1 != b.id1) return a.id1 < b.id1;
		const std::string &x = pop[a.k].id, &y = pop[b.k].id;
		if (x.size() != y.size() || x.size() > 16) {
			int c = x.compare(y);
			if (c != 0) return c < 0;
		}
		return a.k < b.k;
	});
	std::vector<size_t> order(pop.size());
	for (size_t i = 0; i < keys.size(); i++) order[i] = keys[i].k;
	return order;
}

std::vector<const Individual*> tournament_winners(const std::vector<Individual>& scored, const Config& cfg, int next_gen) {
	return tournament_winners(scored, best_first(scored), cfg, next_gen);
}

std::vector<const Individual*> tournament_winners(const std::vector<Individual>& scored, const std::vector<size_t>& order,
                                                  const Config& cfg, int next_gen) {
	long size = cfg.integer("tournamentSize");
	if (size < 1) throw std::runtime_error("tournamentSize must be at least 1");
	uint64_t seed = uint64_t(cfg.integer("seed"));
	// Each group's members best first: the population's order, dealt out
	// by group (groups in their order).  Pointers, not records: a
	// population is large to copy.
	std::map<int, std::vector<const Individual*>> groups;
	{
		std::vector<const Individual*>* last = nullptr;
		int last_group = 0;
		for (size_t k : order) {
			const Individual* m = &scored[k];
			if (!last || m->group != last_group) {
				last = &groups[m->group];
				last_group = m->group;
				if (last->empty()) last->reserve(scored.size());
			}
			last->push_back(m);
		}
	}
	bool unique = cfg.integer("uniqueFitness") != 0;
	if (unique) {
		for (auto& [group, members] : groups) {
			// With uniqueFitness, the first (by id) of each fitness keeps its
			// rank and the others with the same fitness (clones, mostly, or
			// trees that differ only where nothing runs) go below every
			// distinct fitness, in their order.
			std::vector<const Individual*> firsts, repeats;
			for (size_t i = 0; i < members.size(); i++) {
				const Individual* m = members[i];
				bool same = i > 0 && (m->fitness == members[i - 1]->fitness ||
				                      (std::isnan(m->fitness) && std::isnan(members[i - 1]->fitness)));
				(same ? repeats : firsts).push_back(m);
			}
			firsts.insert(firsts.end(), repeats.begin(), repeats.end());
			members.swap(firsts);
		}
	}
	std::vector<const Individual*> out;
	out.reserve(scored.size());
	size_t elite = size_t(std::max(0L, cfg.integer("elitism")));
	// Slot k's generator is Rng(seed, next_gen, make_id(next_gen, k),
	// "tournament"), its key folded here without making the id: the hash
	// of "g<next_gen>.i" once, then the slot's digits.
	const uint64_t gen_key = mix_key(seed, uint64_t(int64_t(next_gen)));
	const uint64_t purpose = hash_string("tournament");
	const std::string prefix = "g" + std::to_string(next_gen) + ".i";
	const uint64_t prefix_hash = hash_string(prefix);
	long slot = 0;
	for (auto& [group, members] : groups) {
		const uint64_t n = members.size();
		const uint64_t limit = n > 1 ? -n % n : 0;  // as Rng::below(n) rejects
		for (size_t i = 0; i < members.size(); i++, slot++) {
			// Elitism: the group's first slots hold its best, in rank order.
			if (i < elite) {
				out.push_back(members[i]);
				continue;
			}
			if (n <= 1) {
				out.push_back(members[0]);
				continue;
			}
			char digits[24];
			char* end = std::to_chars(digits, digits + sizeof digits, slot).ptr;
			uint64_t h = prefix_hash;
			for (const char* c = digits; c < end; c++) h = (h ^ static_cast<unsigned char>(*c)) * 0x100000001b3ULL;
			Rng rng(mix_key(mix_key(gen_key, h), purpose));
			// Members are best first, so the winner is the lowest index drawn.
			// Once the best member is drawn no draw can change the winner, and
			// each slot has its own generator: stopping there keeps the bytes.
			uint64_t best = n;
			for (long t = 0; t < size && best != 0; t++) {
				uint64_t r;
				do r = rng.next();
				while (r < limit);
				best = std::min(best, r % n);
			}
			out.push_back(members[best]);
		}
	}
	return out;
}

std::vector<Individual> breed(const std::vector<Individual>& parents, const Problem& p, const Config& cfg, int next_gen) {
	std::vector<const Individual*> each_parent;
	each_parent.reserve(parents.size());
	for (const Individual& ind : parents) each_parent.push_back(&ind);
	std::vector<Individual> out;
	out.reserve(parents.size());
	breed(each_parent, p, cfg, next_gen, [&](Individual&& child) { out.push_back(std::move(child)); });
	return out;
}

void breed(const std::vector<const Individual*>& parents, const Problem& p, const Config& cfg, int next_gen,
           const std::function<void(Individual&&)>& each) {
	// By group, in the order of the groups, each group's parents in their order.
	std::map<int, std::vector<const Individual*>> groups;
	for (const Individual* ind : parents) groups[ind->group].push_back(ind);
	long first = 0;
	for (auto& [group, members] : groups) {
		breed_group(members, p, cfg, next_gen, first, each);
		first += long(members.size());
	}
}

int cycle_of(const Config& cfg, int gen) {
	if (cfg.str("evolutionType") != "multiGroup") return 1;
	long every = std::max(1L, cfg.integer("groupGenerations"));
	return int((gen - 1) / every + 1);
}

bool regroups(const Config& cfg, int gen) {
	long groups = cfg.str("evolutionType") == "multiGroup" ? std::max(1L, cfg.integer("numGroups")) : 1;
	long every = std::max(1L, cfg.integer("groupGenerations"));
	return groups > 1 && gen % every == 0;
}

std::vector<Individual> regroup(const std::vector<Individual>& scored, const Config& cfg, int gen) {
	long groups = cfg.str("evolutionType") == "multiGroup" ? std::max(1L, cfg.integer("numGroups")) : 1;
	if (!regroups(cfg, gen)) return scored;
	long migrants = cfg.integer("migrants");
	if (migrants > 0) {
		// Migration on a ring instead of a merge: the best `migrants` of
		// each group, copied, take the places of the worst of the next
		// group, all at once (a group's emigrants are its best before any
		// arrive), and the groups stay apart.
		std::map<int, std::vector<size_t>> members;
		for (size_t i = 0; i < scored.size(); i++) members[scored[i].group].push_back(i);
		for (auto& [group, m] : members)
			std::sort(m.begin(), m.end(), [&](size_t a, size_t b) { return fitter(scored[a], scored[b]); });
		std::vector<Individual> out = scored;
		for (auto it = members.begin(); it != members.end(); ++it) {
			auto next = std::next(it) == members.end() ? members.begin() : std::next(it);
			if (next == it) break;
			const std::vector<size_t>& from = it->second;
			const std::vector<size_t>& to = next->second;
			size_t n = std::min({size_t(migrants), from.size(), to.size()});
			for (size_t k = 0; k < n; k++) {
				size_t worst = to[to.size() - 1 - k];
				out[worst] = scored[from[k]];
				out[worst].group = next->first;
			}
		}
		return out;
	}
	std::vector<Individual> out = ranked(scored);
	for (size_t r = 0; r < out.size(); r++) out[r].group = int(r % groups);
	return out;
}

double term_distance(const Individual& a, const Individual& b) {
	double d = 0;
	for (size_t i = 0; i < a.terms.size() && i < b.terms.size(); i++) {
		// A failed individual's terms may be infinite; keep the sum finite.
		double x = std::clamp(a.terms[i].second, -1e15, 1e15), y = std::clamp(b.terms[i].second, -1e15, 1e15);
		if (std::isnan(x)) x = 1e15;
		if (std::isnan(y)) y = 1e15;
		d += (x - y) * (x - y);
	}
	return std::sqrt(d);
}

std::vector<Individual> crowd_children(const std::vector<Individual>& pop, const Problem& p, const Config& cfg,
                                       int next_gen) {
	uint64_t seed = uint64_t(cfg.integer("seed"));
	int limit = node_limit(cfg);
	double mutation = cfg.number("mutationFraction");
	// Random pairs: order each group by a hash of (seed, generation, id), so
	// the pairing never depends on the input's order.
	std::vector<std::pair<uint64_t, const Individual*>> order;
	for (const Individual& ind : pop) order.emplace_back(Rng(seed, next_gen, ind.id, "crowd-pair").next(), &ind);
	std::sort(order.begin(), order.end(), [](const auto& a, const auto& b) {
		if (a.second->group != b.second->group) return a.second->group < b.second->group;
		if (a.first != b.first) return a.first < b.first;
		return a.second->id < b.second->id;
	});
	std::vector<Individual> out;
	auto child_of = [&](const Individual& parent, long index) {
		Individual c = parent;
		c.id = make_id(next_gen, index);
		c.gen = next_gen;
		c.scored = false;
		c.terms.clear();
		c.extra.clear();
		return c;
	};
	for (size_t i = 0; i < order.size(); i += 2) {
		const Individual& a = *order[i].second;
		if (i + 1 == order.size() || order[i + 1].second->group != a.group) {
			// An odd one out is carried over unchanged.
			Individual c = child_of(a, long(out.size()));
			c.op = "copy";
			c.parents = {a.id};
			out.push_back(std::move(c));
			i--;
			continue;
		}
		const Individual& b = *order[i + 1].second;
		Individual ca = child_of(a, long(out.size())), cb = child_of(b, long(out.size()) + 1);
		Rng rng(seed, next_gen, ca.id, "crowd");
		// The pair keeps both parents either way: replacement matches on them.
		bool crossed = crossover_individuals(ca, cb, rng, limit, p.nodes());
		ca.op = cb.op = crossed ? "crowd-crossover" : "crowd-copy";
		ca.parents = {a.id, b.id};
		cb.parents = {b.id, a.id};
		for (Individual* c : {&ca, &cb}) {
			std::string op;
			if (rng.chance(mutation) && mutate_individual(*c, p.nodes(), rng, limit, &op)) c->op = "crowd-" + op;
		}
		out.push_back(std::move(ca));
		out.push_back(std::move(cb));
	}
	return out;
}

std::vector<Individual> crowd_replace(const std::vector<Individual>& parents, const std::vector<Individual>& children,
                                      int gen) {
	std::map<std::string, const Individual*> by_id;
	for (const Individual& p : parents) by_id[p.id] = &p;
	auto parent = [&](const Individual& child, size_t k) -> const Individual& {
		if (child.parents.size() <= k || !by_id.count(child.parents[k]))
			throw std::runtime_error("child " + child.id + ": its parents are not in the parent population");
		return *by_id[child.parents[k]];
	};
	auto survivor = [&](const Individual& child, const Individual& rival) {
		if (!fitter(rival, child) || rival.fitness == child.fitness) return child;
		Individual s = rival;  // the parent survives, in the child's place
		s.id = child.id;
		s.gen = gen;
		s.op = "survivor";
		s.parents = {rival.id};
		return s;
	};
	// Siblings name the same two parents, the other way round.
	std::map<std::pair<std::string, std::string>, std::vector<size_t>> by_parents;
	for (size_t i = 0; i < children.size(); i++)
		if (children[i].parents.size() == 2) by_parents[{children[i].parents[0], children[i].parents[1]}].push_back(i);
	std::vector<Individual> out;
	std::vector<bool> done(children.size());
	for (size_t i = 0; i < children.size(); i++) {
		if (done[i]) continue;
		const Individual& c1 = children[i];
		done[i] = true;
		if (c1.parents.size() < 2) {  // carried over alone
			out.push_back(survivor(c1, parent(c1, 0)));
			continue;
		}
		const Individual &p1 = parent(c1, 0), &p2 = parent(c1, 1);
		size_t j = children.size();
		for (size_t k : by_parents[{p2.id, p1.id}])
			if (!done[k] && k > i) {
				j = k;
				break;
			}
		if (j == children.size()) throw std::runtime_error("child " + c1.id + " has no sibling in the stream");
		done[j] = true;
		const Individual& c2 = children[j];
		bool straight = term_distance(c1, p1) + term_distance(c2, p2) <= term_distance(c1, p2) + term_distance(c2, p1);
		out.push_back(survivor(c1, straight ? p1 : p2));
		out.push_back(survivor(c2, straight ? p2 : p1));
	}
	return out;
}

namespace {

// Individuals ranked within their groups, in the population's order best
// first: (rank, individual).
std::vector<std::pair<long, const Individual*>> group_ranks(const std::vector<Individual>& pop,
                                                            const std::vector<size_t>& order) {
	// Small group numbers count in a table, others in a map.
	std::vector<long> small(64);
	std::map<int, long> rank;
	std::vector<std::pair<long, const Individual*>> out;
	out.reserve(order.size());
	for (size_t k : order) {
		const Individual* p = &pop[k];
		long r = p->group >= 0 && p->group < 64 ? ++small[size_t(p->group)] : ++rank[p->group];
		out.emplace_back(r, p);
	}
	return out;
}

using Ranks = std::vector<std::pair<long, const Individual*>>;

// The Penalty lines into out and the Stats lines into stats, in one pass:
// each record's " CYCLE GROUP GEN RANK" made once, and its numbers copied
// where they are written already.
void append_both(std::string& out, std::string& stats, const std::vector<Individual>& pop, const Ranks& ranks,
                 const std::vector<std::string>& terms, int cycle, bool header, const NumberTexts& written) {
	if (header) {
		out += "Penalty cycle group generation rank";
		for (const std::string& t : terms) out += ' ' + t;
		out += " fitness\n";
	}
	stats.reserve(stats.size() + ranks.size() * 64 + 64);
	if (header) stats += "Stats cycle group generation rank steps failed fitness\n";
	std::vector<char> buf;
	char mid[4 * 24];
	const size_t per = written.per;
	for (const auto& [rank, p] : ranks) {
		const size_t k = size_t(p - pop.data());
		const std::pair<uint32_t, uint32_t>* at = per == p->terms.size() + 1 ? &written.at[k * per] : nullptr;
		auto number = [&](char* q, size_t i, double v) {
			if (at && at[i].second) {
				std::memcpy(q, written.base + at[i].first, at[i].second);
				return q + at[i].second;
			}
			return put_number(q, v);
		};
		char* m = mid;
		for (long v : {long(cycle), long(p->group), long(p->gen), rank}) *m++ = ' ', m = std::to_chars(m, m + 24, v).ptr;
		const size_t mid_size = size_t(m - mid);
		size_t room = 128 + (p->terms.size() + 1) * (kMaxNumberText + 1);
		if (buf.size() < room) buf.resize(room);
		char* const b = buf.data();
		char* q = b;
		std::memcpy(q, "Penalty", 7), q += 7;
		std::memcpy(q, mid, mid_size), q += mid_size;
		for (size_t i = 0; i < p->terms.size(); i++) *q++ = ' ', q = number(q, i + 1, p->terms[i].second);
		*q++ = ' ';
		char* fitness = q;
		q = number(q, 0, p->fitness);
		const size_t fitness_size = size_t(q - fitness);
		*q++ = '\n';
		out.append(b, size_t(q - b));
		// Its Stats line, from the same pieces.
		char line[5 + sizeof mid + 24 + 3 + kMaxNumberText + 1];
		char* r = line;
		std::memcpy(r, "Stats", 5), r += 5;
		std::memcpy(r, mid, mid_size), r += mid_size;
		*r++ = ' ';
		r = std::to_chars(r, r + 24, p->steps < 0 ? 0 : p->steps).ptr;
		std::memcpy(r, p->failed ? " 1 " : " 0 ", 3), r += 3;
		std::memcpy(r, fitness, fitness_size), r += fitness_size;
		*r++ = '\n';
		stats.append(line, size_t(r - line));
	}
}

// A population's Penalty lines and its Stats lines, ranked within groups
// by order (best_first(pop)).
std::pair<std::string, std::string> both_kinds(const std::vector<Individual>& pop, const std::vector<size_t>& order,
                                               const std::vector<std::string>& terms, int cycle, bool header,
                                               const NumberTexts* written = nullptr) {
	static const NumberTexts none;
	std::pair<std::string, std::string> lines;
	lines.first.reserve(pop.size() * (96 + (terms.size() + 2) * 24));
	append_both(lines.first, lines.second, pop, group_ranks(pop, order), terms, cycle, header, written ? *written : none);
	return lines;
}

}  // namespace

std::string stats_lines(const std::vector<Individual>& pop, const std::vector<std::string>& terms, int cycle,
                        bool header) {
	return both_kinds(pop, best_first(pop), terms, cycle, header).first;
}

std::string measure_lines(const std::vector<Individual>& pop, int cycle, bool header) {
	return both_kinds(pop, best_first(pop), {}, cycle, header).second;
}

std::string penalty_and_stats_lines(const std::vector<Individual>& pop, const std::vector<std::string>& terms,
                                    int cycle, bool header) {
	return penalty_and_stats_lines(pop, best_first(pop), terms, cycle, header);
}

std::string penalty_and_stats_lines(const std::vector<Individual>& pop, const std::vector<size_t>& order,
                                    const std::vector<std::string>& terms, int cycle, bool header,
                                    const NumberTexts* written) {
	// One ranking for both.
	auto lines = both_kinds(pop, order, terms, cycle, header, written);
	return lines.first += lines.second;
}

void check_scored(const std::vector<Individual>& pop, const std::vector<std::string>& terms, const std::string& source) {
	for (const Individual& ind : pop) {
		if (!ind.scored) throw InputError(source, 0, 0, "record " + ind.id + " has no (fitness ...): score it with gp-sim first");
		if (ind.terms.size() != terms.size())
			throw InputError(source, 0, 0, "record " + ind.id + " has " + std::to_string(ind.terms.size()) +
			                                   " terms, the problem declares " + std::to_string(terms.size()));
		for (size_t i = 0; i < terms.size(); i++)
			if (ind.terms[i].first != terms[i])
				throw InputError(source, 0, 0, "record " + ind.id + ": term " + std::to_string(i + 1) + " is '" +
				                                   ind.terms[i].first + "', expected '" + terms[i] + "'");
	}
}

}  // namespace gp
