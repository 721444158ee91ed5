#include "gp/sexpr.hpp"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstdint>
#include <cstring>
#include <utility>

namespace gp {

std::string InputError::where() const {
	std::string s = source;
	if (line > 0) s += ":" + std::to_string(line) + ":" + std::to_string(col);
	return s;
}

static const std::string empty_string;

const std::string& Sexp::head() const {
	if (is_list && !items.empty() && items[0].is_atom()) return items[0].atom;
	return empty_string;
}

const Sexp* Sexp::find(std::string_view name) const {
	for (size_t i = 1; i < items.size(); i++)
		if (items[i].head() == name) return &items[i];
	return nullptr;
}

Sexp* Sexp::find(std::string_view name) {
	return const_cast<Sexp*>(static_cast<const Sexp*>(this)->find(name));
}

// A copy of o's own fields without its items.
static Sexp shallow_copy(const Sexp& o) {
	Sexp s;
	s.is_list = o.is_list, s.atom = o.atom, s.line = o.line, s.col = o.col;
	return s;
}

Sexp::Sexp(const Sexp& o) : is_list(o.is_list), atom(o.atom), line(o.line), col(o.col) {
	std::vector<std::pair<Sexp*, const Sexp*>> todo{{this, &o}};
	while (!todo.empty()) {
		auto [to, from] = todo.back();
		todo.pop_back();
		// Filled completely before pointers into it are taken.
		to->items.reserve(from->items.size());
		for (const Sexp& c : from->items) to->items.push_back(shallow_copy(c));
		for (size_t i = 0; i < from->items.size(); i++)
			if (!from->items[i].items.empty()) todo.emplace_back(&to->items[i], &from->items[i]);
	}
}

Sexp& Sexp::operator=(const Sexp& o) {
	if (this != &o) {
		Sexp copy(o);
		*this = std::move(copy);
	}
	return *this;
}

Sexp& Sexp::operator=(Sexp&& o) noexcept {
	if (this != &o) {
		Sexp old(std::move(*this));  // destroyed below, without recursion
		is_list = o.is_list, atom = std::move(o.atom), items = std::move(o.items), line = o.line, col = o.col;
	}
	return *this;
}

Sexp::~Sexp() {
	// Detach every nested list onto a work list, so each destructor that
	// runs sees no items of its own.
	if (items.empty()) return;
	std::vector<Sexp> pending;
	for (Sexp& c : items)
		if (!c.items.empty()) pending.push_back(std::move(c));
	items.clear();
	while (!pending.empty()) {
		Sexp s = std::move(pending.back());
		pending.pop_back();
		for (Sexp& c : s.items)
			if (!c.items.empty()) pending.push_back(std::move(c));
		s.items.clear();
	}
}

Reader::Reader(std::string text, std::string source, int first_line)
    : text_(std::move(text)), source_(std::move(source)), line_(first_line) {}

const CharClass char_class;

Token Reader::quoted(size_t start) {
	// Quoted atoms keep their quotes so they pass through unchanged.  A
	// backslash escapes the next character, but never a newline: a string
	// stays on one line.
	Token t{Token::Atom, {}, line_, col_at(start)};
	size_t pos = start + 1;
	while (pos < text_.size() && text_[pos] != '"' && text_[pos] != '\n')
		pos += text_[pos] == '\\' && pos + 1 < text_.size() && text_[pos + 1] != '\n' ? 2 : 1;
	if (pos >= text_.size() || text_[pos] != '"') throw error(t, "unterminated string");
	pos++;
	t.text = std::string_view(text_).substr(start, pos - start);
	pos_ = pos;
	return t;
}

void Reader::unclosed(const Token& open) {
	skip_space();
	throw error(line_, col_at(pos_), "unexpected end of input: '(' opened at " + std::to_string(open.line) + ":" +
	                             std::to_string(open.col) + " is not closed");
}

Sexp Reader::parse_rest(const Token& open, const Token& head) { return parse_list(open, &head); }

Sexp Reader::parse_list(const Token& open) { return parse_list(open, nullptr); }

Sexp Reader::parse_list(const Token& open, const Token* head) {
	// Iterative, so a deeply nested (or hostile) input cannot overflow the stack.
	std::vector<Sexp> stack;
	std::vector<Token> opens{open};
	Sexp first = Sexp::make_list();
	first.line = open.line, first.col = open.col;
	if (head) {
		Sexp a = Sexp::make_atom(std::string(head->text));
		a.line = head->line, a.col = head->col;
		first.items.push_back(std::move(a));
	}
	stack.push_back(std::move(first));
	for (;;) {
		Token t = next_token();
		Sexp done;
		switch (t.kind) {
		case Token::End: unclosed(opens.back());
		case Token::Open: {
			Sexp l = Sexp::make_list();
			l.line = t.line, l.col = t.col;
			stack.push_back(std::move(l));
			opens.push_back(t);
			continue;
		}
		case Token::Close:
			done = std::move(stack.back());
			stack.pop_back();
			opens.pop_back();
			break;
		case Token::Atom:
			done = Sexp::make_atom(std::string(t.text));
			done.line = t.line, done.col = t.col;
			break;
		}
		if (stack.empty()) return done;
		stack.back().items.push_back(std::move(done));
	}
}

Sexp Reader::parse_from(const Token& t) {
	switch (t.kind) {
	case Token::Open: return parse_list(t);
	case Token::Close: throw error(t, "unexpected ')'");
	case Token::End: throw error(t, "unexpected end of input");
	case Token::Atom: break;
	}
	Sexp a = Sexp::make_atom(std::string(t.text));
	a.line = t.line, a.col = t.col;
	return a;
}

bool Reader::next(Sexp& out) {
	Token t = next_token();
	if (t.kind == Token::End) return false;
	out = parse_from(t);
	return true;
}

std::string read_file(const std::string& path) { return read_file(path, size_t(-1)); }

std::string read_file(const std::string& path, size_t max_bytes) {
	FILE* f = path == "-" ? stdin : std::fopen(path.c_str(), "rb");
	if (!f) throw InputError(path, 0, 0, std::strerror(errno));
	std::string text;
	char buf[1 << 16];
	size_t n;
	bool too_long = false;
	while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) {
		text.append(buf, n);
		if (text.size() > max_bytes) {
			too_long = true;
			break;
		}
	}
	bool bad = std::ferror(f);
	if (f != stdin) std::fclose(f);
	if (too_long) throw InputError(path, 0, 0, "longer than " + std::to_string(max_bytes) + " bytes: not a file this tool reads");
	if (bad) throw InputError(path, 0, 0, "read error");
	return text;
}

std::vector<Sexp> parse_all(const std::string& text, const std::string& source) {
	Reader r(text, source);
	std::vector<Sexp> all;
	Sexp s;
	while (r.next(s)) all.push_back(std::move(s));
	return all;
}

const std::string& atom_at(const Sexp& s, size_t i, const std::string& source, const char* what) {
	if (i >= s.items.size() || !s.items[i].is_atom())
		throw InputError(source, s.line, s.col, std::string("expected ") + what + " in (" + s.head() + " ...)");
	return s.items[i].atom;
}

double number_at(const Sexp& s, size_t i, const std::string& source) {
	double v;
	if (i >= s.items.size() || !s.items[i].is_atom() || !parse_number(s.items[i].atom, v))
		throw InputError(source, s.line, s.col, "expected a number in (" + s.head() + " ...)");
	return v;
}

const Sexp* deeper_than(const Sexp& s, size_t limit) {
	if (!s.is_list) return nullptr;
	if (limit == 0) return &s;
	// Each entry is a list being walked and its next item.
	std::vector<std::pair<const Sexp*, size_t>> stack{{&s, 0}};
	while (!stack.empty()) {
		const Sexp* list = stack.back().first;
		size_t i = stack.back().second++;
		if (i == list->items.size()) {
			stack.pop_back();
			continue;
		}
		const Sexp& c = list->items[i];
		if (!c.is_list) continue;
		if (stack.size() == limit) return &c;
		stack.emplace_back(&c, 0);
	}
	return nullptr;
}

void write(std::string& out, const Sexp& s) {
	if (!s.is_list) {
		out += s.atom;
		return;
	}
	// Iterative: each entry is a list being written and its next item.
	std::vector<std::pair<const Sexp*, size_t>> stack{{&s, 0}};
	out += '(';
	while (!stack.empty()) {
		const Sexp* list = stack.back().first;
		size_t i = stack.back().second++;
		if (i == list->items.size()) {
			out += ')';
			stack.pop_back();
			continue;
		}
		if (i) out += ' ';
		const Sexp& c = list->items[i];
		if (c.is_list) {
			out += '(';
			stack.emplace_back(&c, 0);
		} else {
			out += c.atom;
		}
	}
}

std::string to_string(const Sexp& s) {
	std::string out;
	write(out, s);
	return out;
}

char* put_number(char* p, double v) {
	if (std::isnan(v)) return std::memcpy(p, "nan", 3), p + 3;
	if (std::isinf(v)) return v < 0 ? (std::memcpy(p, "-inf", 4), p + 4) : (std::memcpy(p, "inf", 3), p + 3);
	if (v == 0) return *p = '0', p + 1;  // no "-0"
	// A negative number is its magnitude's shortest form after a '-' (the
	// shortest forms of v and -v differ only in the sign), so a fitness and
	// its error term share one entry below.
	if (v < 0) *p++ = '-', v = -v;
	// Small whole numbers (counts, most terms) are written as integers,
	// the same digits the shortest form gives: below 1e5 no exponent form
	// ("1e+05") is shorter, and a tie goes to the plain digits.
	if (v > -1e5 && v < 1e5) {
		long n = long(v);
		if (double(n) == v) return std::to_chars(p, p + kMaxNumberText, n).ptr;
	}
	// The shortest form costs hundreds of instructions and the same values
	// come back (a fitness in its record, its Penalty and Stats lines; a
	// constant in a parent and its children): the forms last made, by the
	// double's bits.  The text is the same either way.  0 marks an empty
	// slot (0 was written above).
	struct Made {
		uint64_t bits;
		uint32_t size;
		char text[28];
	};
	static_assert(sizeof(Made::text) >= 25, "room for the longest shortest form of a double");
	static thread_local Made made[1024];
	uint64_t bits;
	std::memcpy(&bits, &v, sizeof bits);
	Made& m = made[(bits * 0x9E3779B97F4A7C15ull) >> 54];
	if (m.bits != bits) {
		m.size = uint32_t(std::to_chars(m.text, m.text + sizeof m.text, v).ptr - m.text);
		m.bits = bits;
	}
	std::memcpy(p, m.text, sizeof m.text);
	return p + m.size;
}

void append_number(std::string& out, double v) {
	char buf[kMaxNumberText];
	out.append(buf, put_number(buf, v));
}

std::string format_number(double v) {
	std::string s;
	append_number(s, v);
	return s;
}

// 10^0 ... 10^22: every one an exact double.
static const double kPowersOfTen[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
                                      1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};

// Eight digits at p, when all eight are, appended to w (w * 10^8 + their
// value) in a few operations on one 64-bit word (little-endian machines).
static inline bool eight_digits(const char* p, uint64_t& w) {
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
	uint64_t c;
	std::memcpy(&c, p, 8);
	// Every byte in '0'...'9': its high half is 3, and adding 6 keeps it 3.
	if ((c & 0xF0F0F0F0F0F0F0F0) != 0x3030303030303030 ||
	    ((c + 0x0606060606060606) & 0xF0F0F0F0F0F0F0F0) != 0x3030303030303030)
		return false;
	c -= 0x3030303030303030;
	c = c * 10 + (c >> 8);  // pairs of digits
	c = ((c & 0x000000FF000000FF) * (100 + (1000000ULL << 32)) +
	     ((c >> 16) & 0x000000FF000000FF) * (1 + (10000ULL << 32))) >> 32;
	w = w * 100000000 + c;
	return true;
#else
	return false;
#endif
}

// Digits at p into w, p moved past them.
static inline void digits_into(const char*& p, const char* e, uint64_t& w) {
	while (e - p >= 8 && eight_digits(p, w)) p += 8;
	while (p < e && unsigned(*p - '0') < 10) w = w * 10 + unsigned(*p++ - '0');
}

bool exact_decimal(const char* p, const char* e, double& out) {
	// [-]DIGITS[.DIGITS][(e|E)[+|-]DIGITS] is W * 10^X, W the digits without
	// leading zeros.  When W <= 2^53 and |X| <= 22 both are exact doubles, so
	// W * 10^X (or W / 10^-X) is one correctly rounded operation: the double
	// nearest the decimal, which from_chars gives too (Clinger's fast path).
	// Anything else — other syntax, more digits, a larger power — is left
	// to from_chars.
	bool negative = p < e && *p == '-';
	p += negative;
	auto is_digit = [](char c) { return unsigned(c - '0') < 10; };
	const char* start = p;
	while (p < e && *p == '0') p++;  // leading zeros
	uint64_t w = 0;
	const char* first = p;  // the first significant digit, while w is 0
	digits_into(p, e, w);
	long digits = p - first, x = 0;
	bool any = p > start;
	if (p < e && *p == '.') {
		const char* fraction = ++p;
		if (w == 0)
			while (p < e && *p == '0') p++;
		const char* significant = p;
		digits_into(p, e, w);
		digits += p - significant, x = -(p - fraction);
		any |= p > fraction;
	}
	// More than 19 digits may have wrapped w: from_chars's.
	if (!any || digits > 19) return false;
	if (p < e && (*p == 'e' || *p == 'E')) {
		p++;
		bool down = p < e && *p == '-';
		if (p < e && (*p == '-' || *p == '+')) p++;
		if (p == e) return false;
		long n = 0;
		for (; p < e && is_digit(*p); p++)
			if ((n = n * 10 + (*p - '0')) > 10000) return false;
		x += down ? -n : n;
	}
	if (p != e) return false;
	double v;
	if (w == 0) v = 0;
	else if (w > (uint64_t(1) << 53) || x < -22 || x > 22) return false;
	else v = x < 0 ? double(w) / kPowersOfTen[-x] : double(w) * kPowersOfTen[x];
	out = negative ? -v : v;
	return true;
}

bool parse_number(std::string_view text, double& out) {
	if (text.empty()) return false;
	// Most atoms of a tree are node names: refused at their first
	// character, before any comparison.  A number starts with a digit, a
	// sign or a point; "inf", "nan" (any case, as from_chars reads them)
	// with i or n.
	switch (text[0]) {
	case '0': case '1': case '2': case '3': case '4': case '5': case '6': case '7': case '8': case '9':
	case '+': case '-': case '.': case 'i': case 'I': case 'n': case 'N': break;
	default: return false;
	}
	// Counts ("(gen 10)", "(hits 20)") in a loop of their own: up to 15
	// digits an integer is exactly the double from_chars would give.
	if (text.size() <= 15) {
		uint64_t n = 0;
		size_t i = 0;
		for (; i < text.size() && unsigned(text[i] - '0') < 10; i++) n = n * 10 + uint64_t(text[i] - '0');
		if (i == text.size()) {
			out = double(n);
			return true;
		}
	}
	if (text == "inf" || text == "+inf") { out = INFINITY; return true; }
	if (text == "-inf") { out = -INFINITY; return true; }
	if (text == "nan") { out = NAN; return true; }
	const char* b = text.data();
	const char* e = b + text.size();
	if (*b == '+' && ++b != e && *b == '-') return false;  // "+-1"
	// Long forms (a fitness of 17 digits) come in pairs: a record's fitness
	// and its error term are one number of two signs.  The magnitude of the
	// last one read, by its digits: a number and its negation round alike,
	// so the double is the one from_chars gives.
	struct Last {
		char text[40];
		size_t size = 0;
		double value;
	};
	static thread_local Last last;
	bool negative = *b == '-';
	const char* m = b + negative;
	size_t n = size_t(e - m);
	if (n == last.size && std::memcmp(m, last.text, n) == 0) {
		out = negative ? -last.value : last.value;
		return true;
	}
	// Beyond 17 characters a number has 16 digits or more, which rarely
	// fit the fast path: from_chars reads it at once (either way the double
	// nearest the decimal).
	if (n <= 17 && exact_decimal(b, e, out)) return true;
	auto r = std::from_chars(b, e, out);
	if (r.ec != std::errc() || r.ptr != e) return false;
	if (n <= sizeof last.text && *m != '-' && *m != '+') {
		std::memcpy(last.text, m, n);
		last.size = n;
		last.value = negative ? -out : out;
	}
	return true;
}

}  // namespace gp
