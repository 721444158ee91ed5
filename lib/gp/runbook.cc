#include "gp/runbook.hpp"

#include <algorithm>
#include <chrono>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fcntl.h>
#include <functional>
#include <map>
#include <stdexcept>
#include <sys/stat.h>
#include <tuple>
#include <unistd.h>

#include "gp/evolve.hpp"
#include "gp/records.hpp"
#include "gp/rundir.hpp"
#include "gp/score.hpp"
#include "gp/sexpr.hpp"

namespace gp {

namespace {

double steady_seconds() {
	return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

bool file_exists(const std::string& path, off_t* size = nullptr) {
	struct stat st;
	if (stat(path.c_str(), &st) != 0) return false;
	if (size) *size = st.st_size;
	return true;
}

// Whitespace-separated fields, as awk splits a line.
std::vector<std::string> fields(const std::string& line) {
	std::vector<std::string> out;
	size_t i = 0;
	while (i < line.size()) {
		while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) i++;
		size_t j = i;
		while (j < line.size() && line[j] != ' ' && line[j] != '\t') j++;
		if (j > i) out.push_back(line.substr(i, j - i));
		i = j;
	}
	return out;
}

// All of text written to fd; false (errno set) where a write fails.
bool write_all(int fd, const std::string& text) {
	for (size_t at = 0; at < text.size();) {
		ssize_t n = ::write(fd, text.data() + at, text.size() - at);
		if (n < 0 && errno == EINTR) continue;
		if (n <= 0) return false;
		at += size_t(n);
	}
	return true;
}

// The first whitespace-separated field of s[from, to), as awk's $1.
std::string first_field(const std::string& s, size_t from, size_t to) {
	while (from < to && (s[from] == ' ' || s[from] == '\t')) from++;
	size_t end = from;
	while (end < to && s[end] != ' ' && s[end] != '\t') end++;
	return s.substr(from, end - from);
}

std::string lower(std::string s) {
	for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
	return s;
}

bool has_nan(const std::string& s) { return lower(s).find("nan") != std::string::npos; }

// clock(t) of gp-evolve's progress lines: M:SS, or H:MM:SS from an hour.
std::string clock_text(double t) {
	long s = long(t + 0.5);
	char buf[48];
	if (s >= 3600) std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", s / 3600, s % 3600 / 60, s % 60);
	else std::snprintf(buf, sizeof buf, "%ld:%02ld", s / 60, s % 60);
	return buf;
}

std::string fitness_text(const Individual& ind) { return ind.scored ? format_number(ind.fitness) : ""; }

}  // namespace

double awk_number(const std::string& text) {
	const char* s = text.c_str();
	while (*s == ' ' || *s == '\t' || *s == '\n') s++;
	std::string l = lower(s);
	if (l.compare(0, 4, "+inf") == 0) return HUGE_VAL;
	if (l.compare(0, 4, "-inf") == 0) return -HUGE_VAL;
	if (l.compare(0, 4, "+nan") == 0) return std::nan("");
	if (l.compare(0, 4, "-nan") == 0) return -std::nan("");
	// Only decimal numbers: what strtod takes besides (inf, nan, hex) is 0.
	size_t k = (l[0] == '+' || l[0] == '-') ? 1 : 0;
	if (!(std::isdigit(static_cast<unsigned char>(l[k])) || l[k] == '.')) return 0;
	if (l[k] == '0' && l[k + 1] == 'x') return 0;
	return std::strtod(s, nullptr);
}

std::string awk_g6(double v) {
	if (std::isnan(v)) return std::signbit(v) ? "-nan" : "+nan";
	if (std::isinf(v)) return v < 0 ? "-inf" : "+inf";
	char buf[64];
	std::snprintf(buf, sizeof buf, "%.6g", v);
	return buf;
}

std::string table_header(const std::string& penalty_header) {
	std::vector<std::string> f = fields(penalty_header);
	std::string line = "Gen";
	for (size_t i = 5; i < f.size(); i++)
		line += "\tMax." + f[i] + "\tMin." + f[i] + "\tMean." + f[i] + "\tMedian." + f[i] + "\tStd." + f[i];
	return line + "\tCount\tFailed";
}

std::string table_row(const std::vector<Individual>& pop, const std::vector<size_t>& order, int g) {
	size_t ncols = pop.empty() ? 0 : pop[order[0]].terms.size() + 1;
	std::vector<std::vector<double>> vals(ncols);
	long n = 0, nfailed = 0;
	for (size_t k : order) {
		const Individual& ind = pop[k];
		if (ind.gen != g || ind.terms.size() + 1 != ncols) continue;
		// A value that is not finite is written inf or nan, which leaves the
		// individual out, as failing does.
		bool usable = !ind.failed && std::isfinite(ind.fitness);
		for (const auto& t : ind.terms) usable = usable && std::isfinite(t.second);
		if (!usable) {
			nfailed++;
			continue;
		}
		n++;
		// As written and read back: shortest round trip, negative zero as 0.
		for (size_t i = 0; i + 1 < ncols; i++) vals[i].push_back(ind.terms[i].second == 0 ? 0.0 : ind.terms[i].second);
		vals[ncols - 1].push_back(ind.fitness == 0 ? 0.0 : ind.fitness);
	}
	std::string line = std::to_string(g);
	for (std::vector<double>& v : vals) {
		if (!n) {
			line += "\t-\t-\t-\t-\t-";
			continue;
		}
		double sum = 0;
		for (double x : v) sum += x;
		double mean = sum / double(n), var = 0;
		for (double x : v) var += (x - mean) * (x - mean);
		// The extremes and the median as a sort would place them (the values
		// are finite): the median's place or places found without sorting.
		double lo = v[0], hi = v[0];
		for (double x : v) lo = std::min(lo, x), hi = std::max(hi, x);
		size_t half = size_t(n) / 2;
		std::nth_element(v.begin(), v.begin() + long(half), v.end());
		double m = v[half];
		if (n % 2 == 0) m = (*std::max_element(v.begin(), v.begin() + long(half)) + m) / 2;
		line += "\t" + awk_g6(hi) + "\t" + awk_g6(lo) + "\t" + awk_g6(mean) + "\t" + awk_g6(m) + "\t" +
		        awk_g6(std::sqrt(var / double(n)));
	}
	return line + "\t" + std::to_string(n) + "\t" + std::to_string(nfailed);
}

bool beats(const std::string& f, const std::string& was, bool have) {
	if (f.empty() || has_nan(f)) return false;
	return !have || has_nan(was) || awk_number(f) > awk_number(was);
}

RunBook::RunBook(std::string run, const Config& cfg, const Problem& p, int last, bool tell)
    : run_(std::move(run)), cfg_(cfg), p_(p), terms_(p.term_names()), last_(last),
      gens_(int(cfg.integer("generations"))), per_gen_(cfg.integer("perGenerationOutput")),
      final_(cfg.integer("finalGenerationOutput")), stop_(cfg.str("stopFitness")), tell_(tell) {
	t_run_ = t_start_ = steady_seconds();
	off_t size = 0;
	if (file_exists(path("population"), &size) && size > 0) {
		pop_ = read_records(path("population"), p_, cfg_, true, true);
		if (pop_.empty()) throw std::runtime_error(path("population") + ": no record");
		check_scored(pop_, terms_, path("population"));
		done_ = pop_[0].gen;
		index_population();
	}
	if (file_exists(path("best"), &size) && size > 0) {
		auto best = read_records(path("best"), p_, cfg_, true);
		if (!best.empty()) best_ = std::make_unique<Individual>(std::move(best[0]));
	}
	if (file_exists(path("table"))) table_ = read_file(path("table"));
	have_penalty_ = file_exists(path("penalty"), &size) && size > 0;
	first_ = done_ + 1;
	if (last_ > gens_ || last_ < 1) last_ = gens_;
}

void RunBook::wall_clock(double run_began, int first, double gen_began) {
	wall_ = true;
	t_run_ = run_began;
	first_ = first;
	t_start_ = gen_began;
}

double RunBook::now() const {
	if (!wall_) return steady_seconds();
	return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

std::string RunBook::path(const char* name) const { return run_ + "/" + run_file(name); }

// Written in the run's tmp directory and swapped into place, as gp-evolve's
// own files are renamed into place: a reader sees the old file or the new,
// and a killed run leaves nothing beside them (gp-evolve clears tmp).
//
// The swap is renameat2(RENAME_EXCHANGE), then the old file (now the tmp
// name) is unlinked.  A plain rename(2) over an existing file makes ext4
// (auto_da_alloc) allocate and write out the new file's blocks at once, so
// the old file, still unwritten a generation later, is dropped with blocks
// freed (and discarded) instead of pages: most of a generation's kernel
// time.  The exchange has no such rule, and the unlinked old file goes
// with its pages only.  rename(2) where there is nothing to exchange with
// or the filesystem cannot exchange.
void RunBook::replace(const std::string& file, const std::string& text) const {
	std::string tmp = path("tmp"), base = file.substr(file.rfind('/') + 1);
	std::string t = tmp + "/" + base;
	int fd = ::open(t.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
	if (fd < 0 && errno == ENOENT) {
		if (mkdir(tmp.c_str(), 0777) != 0 && errno != EEXIST)
			throw std::runtime_error("cannot create " + tmp + ": " + std::strerror(errno));
		fd = ::open(t.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
	}
	bool ok = fd >= 0 && write_all(fd, text);
	int err = errno;
	if (fd >= 0 && ::close(fd) != 0 && ok) ok = false, err = errno;
	if (ok) {
		if (::renameat2(AT_FDCWD, t.c_str(), AT_FDCWD, file.c_str(), RENAME_EXCHANGE) == 0) {
			::unlink(t.c_str());
			return;
		}
		err = errno;
		if (err == ENOENT || err == EINVAL || err == ENOSYS || err == EOPNOTSUPP) {
			if (std::rename(t.c_str(), file.c_str()) == 0) return;
			err = errno;
		}
	}
	std::remove(t.c_str());
	throw std::runtime_error("cannot write " + file + ": " + std::strerror(err));
}

// Appended with one write(2) on a descriptor opened once (O_APPEND) and kept
// for the run: a reader sees whole lines, as with stdio, without an open
// and close a generation.
void RunBook::append(const std::string& file, const std::string& text) const {
	int& fd = appending_[file];
	if (fd <= 0) fd = ::open(file.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0666) + 1;
	if (fd <= 0 || !write_all(fd - 1, text)) throw std::runtime_error("cannot append to " + file);
}

RunBook::~RunBook() {
	for (const auto& [file, fd] : appending_)
		if (fd > 0) ::close(fd - 1);
}

void RunBook::index_population() {
	pop_text_.clear();
	pop_at_.clear();
	pop_index_.clear();
	pop_at_.reserve(pop_.size() + 1);
	for (size_t k = 0; k < pop_.size(); k++) {
		pop_at_.push_back(pop_text_.size());
		write_individual(pop_text_, pop_[k], p_.nodes());
	}
	pop_at_.push_back(pop_text_.size());
	best_first_ = best_first(pop_);
	numbers_as_written(numbers_, pop_text_, pop_at_, pop_, terms_);
}

void numbers_as_written(NumberTexts& out, const std::string& text, const std::vector<size_t>& at,
                        const std::vector<Individual>& pop, const std::vector<std::string>& terms) {
	// write_individual writes " (fitness F) (terms (NAME V) ...)" once in a
	// record's line, before any field it does not know (names, ids and ops
	// are atoms: no space, no parenthesis), F and each V by put_number.
	// The fields before it are found from parenthesis to parenthesis.
	out.base = text.data();
	out.per = terms.size() + 1;
	out.at.assign(pop.size() * out.per, {0, 0});
	if (text.size() >= (size_t(1) << 32)) return;
	const char* const base = text.data();
	for (size_t k = 0; k < pop.size() && k + 1 < at.size(); k++) {
		const char* p = base + at[k] + 1;
		const char* const e = base + at[k + 1];
		std::pair<uint32_t, uint32_t>* const found = &out.at[k * out.per];
		auto is = [&](const char* s, size_t n) {
			if (size_t(e - p) < n || std::memcmp(p, s, n) != 0) return false;
			p += n;
			return true;
		};
		auto value = [&](size_t i) {
			const char* v = p;
			p = static_cast<const char*>(std::memchr(p, ')', size_t(e - p)));
			if (!p || p == v) return false;
			found[i] = {uint32_t(v - base), uint32_t(p - v)};
			p++;
			return true;
		};
		bool ok = false;
		while ((p = static_cast<const char*>(std::memchr(p, '(', size_t(e - p))))) {
			p++;
			if (*p == 'f') {
				ok = is("fitness ", 8) && value(0) && is(" (terms", 7);
				break;
			}
			if (*p == 't' || *p == 'c') break;  // (terms, (ctl: no fitness
		}
		for (size_t i = 0; ok && i < terms.size(); i++)
			ok = is(" (", 2) && is(terms[i].data(), terms[i].size()) && is(" ", 1) && value(i + 1);
		ok = ok && is(")", 1);
		if (!ok) std::fill(found, found + out.per, std::pair<uint32_t, uint32_t>(0, 0));
	}
}

std::string RunBook::slices(const std::vector<size_t>& which, size_t n) const {
	std::string out;
	for (size_t i = 0; i < which.size() && i < n; i++)
		out.append(pop_text_, pop_at_[which[i]], pop_at_[which[i] + 1] - pop_at_[which[i]]);
	return out;
}

std::string RunBook::records_of(const std::vector<const Individual*>& chosen) const {
	std::string out;
	out.reserve(pop_text_.size() + pop_text_.size() / 8);
	const Individual* const first = pop_.data();
	const Individual* const end = first + pop_.size();
	for (const Individual* ind : chosen) {
		// A record of the checkpoint is its slice of the text; a copy of
		// one (the groups dealt out again) is found by its id, and is its
		// slice too where it kept its group.
		size_t k = pop_.size();
		if (!std::less<const Individual*>()(ind, first) && std::less<const Individual*>()(ind, end)) {
			k = size_t(ind - first);
		} else {
			if (pop_index_.empty())
				for (size_t j = 0; j < pop_.size(); j++) pop_index_.emplace(pop_[j].id, j);
			auto at = pop_index_.find(ind->id);
			if (at != pop_index_.end() && pop_[at->second].group == ind->group) k = at->second;
		}
		if (k < pop_.size()) out.append(pop_text_, pop_at_[k], pop_at_[k + 1] - pop_at_[k]);
		else write_individual(out, *ind, p_.nodes());
	}
	return out;
}

bool RunBook::keep(int g, std::vector<Individual>&& scored, double scoring_started, double t_scored) {
	if (scored.empty()) throw std::runtime_error("generation " + std::to_string(g) + " has no record");
	// The generation as population.sx will have it, and its records best
	// first (fitter is a total order: ties go by id).
	pop_.swap(scored);
	index_population();
	const std::vector<size_t>& best_first = best_first_;
	// The generation file: its perGenerationOutput best, best first.
	replace(run_ + "/" + generation_file(g), slices(best_first, size_t(std::max(per_gen_, 0L))));
	// The stats lines of the generation (their headers only once).
	int cycle = cycle_of(cfg_, g);
	std::string stats = penalty_and_stats_lines(pop_, best_first, terms_, cycle, !have_penalty_, &numbers_);
	double steps = 0;
	for (const Individual& ind : pop_) steps += double(ind.steps < 0 ? 0 : ind.steps);
	// The table row (table.awk over this generation's lines).
	std::string header = stats_lines({}, terms_, cycle, true);
	header.pop_back();
	std::string head_row = table_header(header), row = table_row(pop_, best_first, g);
	double t_end = now();
	// The best ever: this generation's best when it beats best.sx scored
	// again in this generation (a regression scores the same in every
	// generation: no need).
	const Individual& top = pop_[best_first[0]];
	bool had_best = best_ != nullptr;
	std::string was = had_best ? best_fitness_at(g) : "";
	if (beats(fitness_text(top), was, had_best)) {
		std::string line = slices(best_first, 1);
		replace(path("best"), line);
		best_ = std::make_unique<Individual>(top);
		// It is scored again in later generations where scores change with
		// the generation: its trees, where the records were read without
		// them (kCtlTextOnly), from its line.
		bool trees = true;
		for (const Controller& c : best_->controllers) trees = trees && !c.tree.nodes.empty();
		if (!trees && p_.scores_by_generation())
			*best_ = parse_population(line, path("best"), p_.nodes(), 0).at(0);
	}
	append(path("penalty"), stats);
	have_penalty_ = true;
	// The table: its rows before this generation, then this one's (all of
	// it again from the header when it had other columns, or none).
	std::string table;
	size_t eol = table_.find('\n');
	if (!table_.empty() && table_.compare(0, eol, head_row) == 0) {
		for (size_t i = 0; i < table_.size();) {
			size_t e = table_.find('\n', i);
			if (e == std::string::npos) e = table_.size();
			if (i == 0 || awk_number(first_field(table_, i, e)) < g) table.append(table_, i, e - i).push_back('\n');
			i = e + 1;
		}
	} else {
		table = head_row + "\n";
	}
	table += row + "\n";
	replace(path("table"), table);
	table_ = std::move(table);
	// The log line, and the progress line.
	std::string b = fitness_text(top), ever = best_ ? fitness_text(*best_) : "";
	double took = t_scored - scoring_started;
	char line[512];
	std::snprintf(line, sizeof line, "generation %d of %d: best fitness %s (scoring %.3f s of %.3f s, %.0f steps, %.0f steps/s)\n",
	              g, gens_, b.c_str(), took, t_end - t_start_, steps, took > 0 ? steps / took : 0.0);
	append(path("log"), line);
	if (tell_) {
		double el = t_end - t_run_;
		std::string ever_gen = best_ ? std::to_string(best_->gen) : "";
		std::fprintf(stderr, "gp-evolve: generation %d/%d best %s, best ever %s (generation %s), elapsed %s, ETA %s\n", g,
		             gens_, b.c_str(), ever.c_str(), ever_gen.c_str(), clock_text(el).c_str(),
		             clock_text(el * (last_ - g) / (g - first_ + 1)).c_str());
		std::fflush(stderr);
	}
	bool stop = !stop_.empty() && !ever.empty() && !has_nan(ever) && awk_number(ever) >= awk_number(stop_);
	// The checkpoint comes last: once it is in place, generation g is done.
	replace(path("population"), pop_text_);
	done_ = g;
	t_start_ = t_end;
	if (stop) {
		replace(path("final"), slices(best_first, size_t(std::max(final_, 0L))));
		std::string why = "stopped after generation " + std::to_string(g) + " of " + std::to_string(gens_) +
		                  ": best fitness " + ever + " reached stopFitness " + stop_ + "\n";
		append(path("log"), why);
		replace(path("complete"), why);
		return false;
	}
	if (g >= last_) {
		if (g == gens_) replace(path("final"), slices(best_first, size_t(std::max(final_, 0L))));
		return false;
	}
	return true;
}

std::string RunBook::best_fitness_at(int g) const {
	if (!p_.scores_by_generation()) return fitness_text(*best_);
	std::vector<Individual> now{*best_};
	EvalContext ctx;
	ctx.seed = uint64_t(cfg_.integer("seed"));
	ctx.generations = gens_;
	ctx.generation = g;
	score_population(now, p_, ctx, false, 1, {});
	return fitness_text(now[0]);
}

void RunBook::recover() {
	best_.reset();
	std::string best_text;
	for (int g = 1; g <= done_; g++) {
		std::string file = run_ + "/" + generation_file(g);
		off_t size = 0;
		if (!file_exists(file, &size) || size == 0) continue;
		std::vector<Individual> top = read_records(file, p_, cfg_, true);
		if (top.empty()) continue;
		bool had = best_ != nullptr;
		if (beats(fitness_text(top[0]), had ? best_fitness_at(g) : "", had)) {
			std::string text = read_file(file);
			best_text = text.substr(0, text.find('\n') + 1);
			best_ = std::make_unique<Individual>(std::move(top[0]));
		}
	}
	if (best_) replace(path("best"), best_text);
}

}  // namespace gp
