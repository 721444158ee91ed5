// An individual: one record of a stream.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <memory>
#include <new>
#include <string>
#include <utility>
#include <vector>

#include "gp/sexpr.hpp"
#include "gp/tree.hpp"

namespace gp {

// A vector whose first N elements live inside it: a record's few parents
// and terms cost no allocation of their own, when read or copied (a read
// allocated for each before, a fifth of a record's reading).  The part of
// std::vector's interface the toolkit uses; elements past N move to the heap.
template <class T, size_t N>
class InlineVector {
public:
	using value_type = T;
	using size_type = size_t;
	using reference = T&;
	using const_reference = const T&;
	using iterator = T*;
	using const_iterator = const T*;

	InlineVector() = default;
	InlineVector(std::initializer_list<T> items) { append(items.begin(), items.end()); }
	InlineVector(const InlineVector& o) { append(o.begin(), o.end()); }
	InlineVector(InlineVector&& o) noexcept { take(o); }
	~InlineVector() {
		clear();
		release();
	}
	InlineVector& operator=(const InlineVector& o) {
		if (this != &o) assign(o.begin(), o.end());
		return *this;
	}
	InlineVector& operator=(InlineVector&& o) noexcept {
		if (this != &o) {
			clear();
			release();
			take(o);
		}
		return *this;
	}
	InlineVector& operator=(std::initializer_list<T> items) {
		assign(items.begin(), items.end());
		return *this;
	}

	size_t size() const { return size_; }
	bool empty() const { return size_ == 0; }
	size_t capacity() const { return capacity_; }
	T* data() { return heap_ ? heap_ : reinterpret_cast<T*>(inline_); }
	const T* data() const { return heap_ ? heap_ : reinterpret_cast<const T*>(inline_); }
	T* begin() { return data(); }
	T* end() { return data() + size_; }
	const T* begin() const { return data(); }
	const T* end() const { return data() + size_; }
	T& operator[](size_t i) { return data()[i]; }
	const T& operator[](size_t i) const { return data()[i]; }
	T& front() { return data()[0]; }
	const T& front() const { return data()[0]; }
	T& back() { return data()[size_ - 1]; }
	const T& back() const { return data()[size_ - 1]; }

	void reserve(size_t n) {
		if (n > capacity_) grow(n);
	}
	template <class... Args>
	T& emplace_back(Args&&... args) {
		if (size_ == capacity_) {
			// Made before the move, so an argument that is one of the
			// elements is read before it moves.
			T v(std::forward<Args>(args)...);
			grow(2 * capacity_);
			T* at = new (data() + size_) T(std::move(v));
			size_++;
			return *at;
		}
		T* at = new (data() + size_) T(std::forward<Args>(args)...);
		size_++;
		return *at;
	}
	void push_back(const T& v) { emplace_back(v); }
	void push_back(T&& v) { emplace_back(std::move(v)); }
	void pop_back() { data()[--size_].~T(); }
	void resize(size_t n) {
		while (size_ > n) pop_back();
		reserve(n);
		while (size_ < n) emplace_back();
	}
	void clear() {
		std::destroy(begin(), end());
		size_ = 0;
	}
	// Element by element, so the elements already there keep their room
	// (a string assigned reuses its buffer).
	template <class It>
	void assign(It first, It last) {
		size_t i = 0;
		for (; i < size_ && first != last; ++i, ++first) data()[i] = *first;
		while (size_ > i) pop_back();
		append(first, last);
	}

	friend bool operator==(const InlineVector& a, const InlineVector& b) {
		return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin());
	}
	friend bool operator!=(const InlineVector& a, const InlineVector& b) { return !(a == b); }

private:
	template <class It>
	void append(It first, It last) {
		for (; first != last; ++first) emplace_back(*first);
	}
	// Room for n elements on the heap, the elements moved there.
	void grow(size_t n) {
		T* room = std::allocator<T>().allocate(n);
		std::uninitialized_move(begin(), end(), room);
		std::destroy(begin(), end());
		release();
		heap_ = room, capacity_ = n;
	}
	void release() {
		if (heap_) std::allocator<T>().deallocate(heap_, capacity_);
		heap_ = nullptr, capacity_ = N;
	}
	// o's elements, o left empty.
	void take(InlineVector& o) {
		if (o.heap_) {
			heap_ = o.heap_, size_ = o.size_, capacity_ = o.capacity_;
			o.heap_ = nullptr, o.size_ = 0, o.capacity_ = N;
			return;
		}
		std::uninitialized_move(o.begin(), o.end(), data());
		size_ = o.size_;
		o.clear();
	}
	alignas(T) unsigned char inline_[N * sizeof(T)];
	T* heap_ = nullptr;  // nullptr: the elements are in inline_
	size_t size_ = 0, capacity_ = N;
};

struct Controller {
	std::string name;
	Tree tree;
};

// A record's parents (two at most from the toolkit's operators), its
// fitness terms ((error E) (hits H); a character's few) and its
// controllers (one for a regression; a character's many are on the heap).
using Parents = InlineVector<std::string, 2>;
using Terms = InlineVector<std::pair<std::string, double>, 4>;
using Controllers = InlineVector<Controller, 1>;

struct Individual {
	std::string id;  // "g3.i17"
	int gen = 0;
	int group = 0;
	std::string op;  // "random", "crossover", "grow", "copy" ...
	Parents parents;
	bool scored = false;
	double fitness = 0;
	Terms terms;
	long steps = -1;      // simulation steps (or data points) scored, -1 when not recorded
	bool failed = false;  // broke a hard constraint or gave a non-finite value when scored
	Controllers controllers;
	// The bodies of the automatically defined functions, adf0 ... in order
	// (gp-nodes(7)); empty unless the config asks for ADFs.
	Controllers adfs;
	std::vector<Sexp> extra;  // fields this toolkit does not know, passed through unchanged
	// The record's " (ctl ...)" field exactly as it was read, when a reader
	// was asked to keep it and it is character for character what
	// write_individual writes for these controllers; write_individual then
	// copies it instead of writing the trees again.  Empty otherwise.  Only
	// tools that change no tree keep it (gp-sim, gp-select): whatever
	// changes a controller clears it.  Read with kCtlTextOnly, the
	// controllers it holds have their names and empty trees.
	std::string ctl_text;
	int line = 0, col = 0;    // where the record starts in the stream it was read from

	Controller* controller(const std::string& name);
	const Controller* controller(const std::string& name) const;
	size_t node_count() const;
	// The ADF bodies for NodeSet::expand, adfs[k] for adf k.
	std::vector<const Tree*> adf_trees() const;
};

// keep_ctl_text, for every reader below: 0 builds the trees only; 1 (true)
// also keeps each record's (ctl ...) text where it is as written
// (Individual::ctl_text), for tools that change no tree; kCtlTextOnly keeps
// the text the same way but builds no tree where it is kept (the trees are
// checked as they are read, and left empty), for tools that never look at
// a tree (gp-select): the records read and written are the same.
constexpr int kCtlTextOnly = 2;

// Reads one `(ind ...)` record starting at `first`; `node_limit` > 0
// rejects larger controllers.  A field given twice, a controller given
// twice and a negative (gen N) are refused at their line:col.
Individual read_individual(Reader& r, const Token& first, const NodeSet& nodes, int node_limit,
                           int keep_ctl_text = 0);
// The same from an already parsed expression.
Individual read_individual(const Sexp& s, const NodeSet& nodes, const std::string& source, int node_limit);
// The two ways read_individual reads, for the tests that hold them to each
// other.  read_written takes a record laid out as write_individual writes
// it (known fields only, one space between items, no ADFs) straight from
// the characters after its '(': it fills ind and returns how many it read,
// or returns 0 for anything else — another layout, or a record
// read_tokens would refuse.  read_tokens reads any record token by token
// and words every error.
// With keep_ctl_text, ind.ctl_text is set where the (ctl ...) field is as
// written.
size_t read_written(std::string_view text, const NodeSet& nodes, int node_limit, Individual& ind,
                    int keep_ctl_text = 0);
Individual read_tokens(Reader& r, const Token& first, const NodeSet& nodes, int node_limit);
// Writes one record on one line, with a trailing newline.
void write_individual(std::string& out, const Individual& ind, const NodeSet& nodes);

// Reads every record of a file ("-" for standard input).
std::vector<Individual> read_population(const std::string& path, const NodeSet& nodes, int node_limit,
                                        int keep_ctl_text = 0);
// Reads every record of `text`, errors naming `source`.
// keep_ctl_text: each record keeps its (ctl ...) text where it is as written
// (Individual::ctl_text), for tools that change no tree.  share_repeats:
// a record on a line of its own that repeats an earlier such line character
// for character (a parent chosen several times) is a copy of the record read
// there, placed at its own line:col.  first_line: the line of `source` the
// text starts on.  With `order`, a repeat is not copied: the records come
// back once each, and *order lists, record by record as read, the place of
// each in the result.
std::vector<Individual> parse_population(std::string text, const std::string& source, const NodeSet& nodes,
                                         int node_limit, int keep_ctl_text = 0, bool share_repeats = false,
                                         int first_line = 1, std::vector<size_t>* order = nullptr);

// The same into `pop`, whose records (from an earlier read) lend their room
// to the new ones, so a tool reading a generation after another allocates
// next to nothing; pop ends with exactly the records read.
void parse_population_into(std::vector<Individual>& pop, std::string text, const std::string& source,
                           const NodeSet& nodes, int node_limit, int keep_ctl_text = 0,
                           bool share_repeats = false, int first_line = 1, std::vector<size_t>* order = nullptr);
// An Individual as a new one but for the room its strings and vectors hold,
// and its controllers, which read_written assigns (and cuts to those read).
void clear_record(Individual& ind);

// "g3.i17" for generation 3, index 17.
std::string make_id(int gen, long index);

// Orders individuals best first: higher fitness (NaN below all), then id, so ties are
// broken the same way everywhere.  Inline: selection and ranking call it
// for every comparison of their sorts and tournaments.
inline bool fitter(const Individual& a, const Individual& b) {
	// Different numbers decide at once; NaN (a record may say "(fitness
	// nan)") compares false both ways and ranks below every number, so this
	// stays a strict weak ordering.
	if (a.fitness > b.fitness) return true;
	if (a.fitness < b.fitness) return false;
	bool a_nan = std::isnan(a.fitness), b_nan = std::isnan(b.fitness);
	if (a_nan != b_nan) return b_nan;
	return a.id < b.id;
}

}  // namespace gp
