#include "gp/records.hpp"

#include <algorithm>
#include <stdexcept>
#include <cstdint>
#include <functional>
#include <string_view>

#include "gp/cli.hpp"

namespace gp {

namespace {

std::string listing(const std::vector<std::string>& names) {
	std::string s;
	for (const std::string& n : names) s += (s.empty() ? "" : " ") + n;
	return s;
}

}  // namespace

void check_records(const std::vector<Individual>& pop, const Problem& p, const Config& cfg, const std::string& source,
                   bool unique_ids) {
	long groups = cfg.str("evolutionType") == "multiGroup" ? cfg.integer("numGroups") : 1;
	std::string character = cfg.str("character");
	// The ids read so far: an open-addressing table of record indexes, room
	// kept from call to call (a serving tool checks every generation), so
	// a record costs a hash and a comparison or two, no allocation.
	static thread_local std::vector<uint32_t> slots;
	size_t mask = 0;
	if (unique_ids) {
		size_t room = 16;
		while (room < 2 * pop.size()) room *= 2;
		if (slots.size() < room) slots.resize(room);
		mask = room - 1;
		std::fill(slots.begin(), slots.begin() + long(room), 0u);  // 0: empty, else index + 1
	}
	// The controllers each record must have: asked for once where they do
	// not depend on the record.
	const bool by_record = p.controllers_by_record();
	std::vector<std::string> want;
	for (const Individual& ind : pop) {
		auto fail = [&](const std::string& msg) { return InputError(source, ind.line, ind.col, msg); };
		if (unique_ids) {
			size_t h = std::hash<std::string_view>()(ind.id) & mask;
			for (;; h = (h + 1) & mask) {
				if (slots[h] == 0) {
					slots[h] = uint32_t(&ind - pop.data()) + 1;
					break;
				}
				const Individual& first = pop[slots[h] - 1];
				if (first.id == ind.id)
					throw fail("duplicate id '" + ind.id + "' (also at " + std::to_string(first.line) + ":" +
					           std::to_string(first.col) + ")");
			}
		}
		if (ind.group < 0 || ind.group >= groups)
			throw fail("record " + ind.id + " is in (group " + std::to_string(ind.group) + "), outside the " +
			           (groups == 1 ? std::string("one group (group 0)")
			                        : std::to_string(groups) + " groups (0 to " + std::to_string(groups - 1) + ")") +
			           " of this config");
		if (by_record || &ind == pop.data()) {
			try {
				want = p.record_controllers(ind);
			} catch (const std::runtime_error& e) {
				throw fail(e.what());
			}
		}
		// As the writers write them: the controllers wanted, in their order.
		bool in_order = ind.controllers.size() == want.size();
		for (size_t k = 0; in_order && k < want.size(); k++) in_order = ind.controllers[k].name == want[k];
		if (in_order) continue;
		for (const Controller& c : ind.controllers)
			if (std::find(want.begin(), want.end(), c.name) == want.end())
				throw fail("record " + ind.id + " has controller '" + c.name + "', which character '" + character +
				           "' does not drive (its controllers: " + listing(want) + ")");
		for (const std::string& name : want)
			if (!ind.controller(name))
				throw fail("record " + ind.id + " has no controller '" + name + "' for character '" + character + "'");
	}
}

std::vector<Individual> read_records(const std::string& path, const Problem& p, const Config& cfg, bool unique_ids,
                                     int keep_ctl_text) {
	std::vector<Individual> pop = read_population(path, p.nodes(), int(cfg.integer("nodeLimit")), keep_ctl_text);
	check_records(pop, p, cfg, path == "-" ? "<stdin>" : path, unique_ids);
	return pop;
}

namespace {

constexpr size_t kChunk = 1 << 20;

template <class Each>
void write_chunked(size_t n, Each record, const Problem& p) {
	std::string text;
	text.reserve(kChunk + (kChunk >> 2));
	for (size_t i = 0; i < n; i++) {
		write_individual(text, record(i), p.nodes());
		if (text.size() >= kChunk) write_stdout(text), text.clear();
	}
	if (!text.empty() || n == 0) write_stdout(text);
}

}  // namespace

void write_records(const std::vector<Individual>& pop, const Problem& p) {
	write_chunked(pop.size(), [&](size_t i) -> const Individual& { return pop[i]; }, p);
}

void write_records(const std::vector<const Individual*>& pop, const Problem& p) {
	write_chunked(pop.size(), [&](size_t i) -> const Individual& { return *pop[i]; }, p);
}

}  // namespace gp
