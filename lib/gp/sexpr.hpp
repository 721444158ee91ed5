// One S-expression reader and writer for every tool.
#pragma once
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace gp {

// An error in some input, with the place it was found.  Tools print it as
// "tool: source:line:col: message".
struct InputError : std::runtime_error {
	std::string source;
	int line, col;
	InputError(std::string src, int l, int c, const std::string& msg)
	    : std::runtime_error(msg), source(std::move(src)), line(l), col(c) {}
	std::string where() const;  // "source:line:col"
};

// A parsed S-expression: an atom or a list.
struct Sexp {
	bool is_list = false;
	std::string atom;
	std::vector<Sexp> items;
	int line = 0, col = 0;

	// Copying, assigning and destroying work without recursion, so a deeply
	// nested input cannot overflow the stack.
	Sexp() = default;
	Sexp(const Sexp& o);
	Sexp(Sexp&& o) noexcept = default;
	Sexp& operator=(const Sexp& o);
	Sexp& operator=(Sexp&& o) noexcept;
	~Sexp();

	static Sexp make_atom(std::string text) { Sexp s; s.atom = std::move(text); return s; }
	static Sexp make_list(std::vector<Sexp> items = {}) { Sexp s; s.is_list = true; s.items = std::move(items); return s; }

	bool is_atom() const { return !is_list; }
	// The head atom of a list, or "" when there is none.
	const std::string& head() const;
	// The first sub-list whose head is `name`, or nullptr.
	const Sexp* find(std::string_view name) const;
	Sexp* find(std::string_view name);
};

// Reads top-level expressions one after another.  Accepts any whitespace,
// ';' comments to the end of a line, and expressions spanning many lines.
struct Token {
	enum Kind { Open, Close, Atom, End } kind;
	std::string_view text;  // the atom (valid while the Reader lives)
	int line, col;
};

class Reader {
public:
	// first_line: the line the text starts on in its source (a generation
	// read from a longer stream), so every place named is the source's.
	Reader(std::string text, std::string source, int first_line = 1);
	// Reads the next top-level expression; false at the end of input.
	bool next(Sexp& out);
	const std::string& source() const { return source_; }
	InputError error(int line, int col, const std::string& msg) const { return InputError(source_, line, col, msg); }
	InputError error(const Token& at, const std::string& msg) const { return error(at.line, at.col, msg); }

	// The token level, for readers that build their own structures (trees)
	// without going through Sexp.  Inline: the record readers call it once a
	// node.
	inline Token next_token();
	inline Token peek_token();
	// Builds the rest of a list whose '(' was just read.
	Sexp parse_list(const Token& open);
	// The same when its first item, the atom `head`, was read too.
	Sexp parse_rest(const Token& open, const Token& head);
	size_t size() const { return text_.size(); }
	// Builds one expression starting with `first`.
	Sexp parse_from(const Token& first);
	// Throws the error for input that ends inside a list opened at `open`.
	[[noreturn]] void unclosed(const Token& open);
	// The text from the reading place on, and a move past n characters of
	// it that hold no newline: for readers that scan a layout they know
	// straight from the characters (read_individual).
	std::string_view rest() const { return std::string_view(text_).substr(pos_); }
	void skip(size_t n) { pos_ += n; }

private:
	inline void skip_space();
	Token quoted(size_t start);
	Sexp parse_list(const Token& open, const Token* head);
	int col_at(size_t pos) const { return int(pos - line_start_) + 1; }
	std::string text_, source_;
	size_t pos_ = 0;
	// The line of pos_ and where it starts: a column is its distance from
	// there, so no character but a newline updates the place.
	int line_ = 1;
	size_t line_start_ = 0;
};

// Characters that end an atom, and those that are space.
struct CharClass {
	bool delimiter[256] = {};
	bool space[256] = {};
	CharClass() {
		for (unsigned char c : {'(', ')', ';', ' ', '\t', '\n', '\r', '\f', '\v'}) delimiter[c] = true;
		for (unsigned char c : {' ', '\t', '\n', '\r', '\f', '\v', ';'}) space[c] = true;
	}
};
extern const CharClass char_class;

// On the small helpers of a reader's inner loop (lambdas that move its
// cursor): inlined, the cursor stays in a register instead of memory.
#define GP_INLINE __attribute__((always_inline))

// The end of the atom that starts at p: the first delimiter in [p, e), or e.
// Eight characters a step where eight remain (little-endian machines): an
// id or a name is mostly one step, where a loop over the characters takes
// one test (and one mispredicted exit) a character.  Each mask below marks
// a byte of one class, its lowest mark exactly the first such byte (the
// borrow of a subtraction runs upwards only): below '!' (space and the
// control characters), '(' or ')', ';'.  The first marked byte is checked
// in the table, since not every control character ends an atom.
GP_INLINE inline const char* atom_end(const char* p, const char* e) {
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
	constexpr uint64_t ones = 0x0101010101010101ull, highs = 0x8080808080808080ull;
	while (e - p >= 8) {
		uint64_t w;
		std::memcpy(&w, p, 8);
		const uint64_t parens = (w ^ 0x2828282828282828ull) & 0xFEFEFEFEFEFEFEFEull;  // 0 for '(' and ')'
		const uint64_t semicolons = w ^ 0x3B3B3B3B3B3B3B3Bull;
		const uint64_t marks = (((w - 0x21 * ones) & ~w) | ((parens - ones) & ~parens) |
		                        ((semicolons - ones) & ~semicolons)) & highs;
		if (marks) {
			p += __builtin_ctzll(marks) >> 3;
			if (char_class.delimiter[static_cast<unsigned char>(*p)]) return p;
			p++;  // a control character that ends no atom: go on after it
			continue;
		}
		p += 8;
	}
#endif
	while (p < e && !char_class.delimiter[static_cast<unsigned char>(*p)]) p++;
	return p;
}

inline void Reader::skip_space() {
	const char* const b = text_.data();
	const char* const e = b + text_.size();
	const char* p = b + pos_;
	while (p < e && char_class.space[static_cast<unsigned char>(*p)]) {
		char c = *p++;
		if (c == '\n') {
			line_++, line_start_ = size_t(p - b);
		} else if (c == ';') {
			while (p < e && *p != '\n') p++;
		}
	}
	pos_ = size_t(p - b);
}

inline Token Reader::next_token() {
	skip_space();
	Token t{Token::End, {}, line_, col_at(pos_)};
	if (pos_ >= text_.size()) return t;
	const char* const b = text_.data();
	char c = b[pos_];
	if (c == '(' || c == ')') {
		t.kind = c == '(' ? Token::Open : Token::Close;
		pos_++;
		return t;
	}
	if (c == '"') return quoted(pos_);
	const char* const p = atom_end(b + pos_ + 1, b + text_.size());
	t.kind = Token::Atom;
	t.text = std::string_view(b + pos_, size_t(p - (b + pos_)));
	pos_ = size_t(p - b);
	return t;
}

inline Token Reader::peek_token() {
	size_t pos = pos_, line_start = line_start_;
	int line = line_;
	Token t = next_token();
	pos_ = pos, line_ = line, line_start_ = line_start;
	return t;
}

// Reads a whole file ("-" is standard input) into a string; throws
// InputError naming the file when it cannot be read.
std::string read_file(const std::string& path);
// The same, refusing (at path, without reading on) input longer than
// max_bytes, so a device such as /dev/zero cannot hang a reader.
std::string read_file(const std::string& path, size_t max_bytes);
// Parses every top-level expression of `text`.
std::vector<Sexp> parse_all(const std::string& text, const std::string& source);

// The first list (in reading order) nested more than `limit` lists deep
// inside s (s itself at depth 1), or nullptr: readers that walk an
// expression recursively refuse deeper input at its line:col.
const Sexp* deeper_than(const Sexp& s, size_t limit);

// The fields of a form, for the readers of files: item i of list s as a name
// atom, or as a number atom (also inf and nan).  A missing item, a list, or
// an atom that is no number is refused at s's line:col as
// "expected WHAT in (HEAD ...)" (WHAT is "a number" for number_at).
const std::string& atom_at(const Sexp& s, size_t i, const std::string& source, const char* what = "a name");
double number_at(const Sexp& s, size_t i, const std::string& source);

// Writes on one line: "(a b (c d))" (without recursion).
void write(std::string& out, const Sexp& s);
std::string to_string(const Sexp& s);

// Shortest decimal form that reads back to the same double.
std::string format_number(double v);
void append_number(std::string& out, double v);
// The same written at p (room for kMaxNumberText characters); returns the end.
constexpr size_t kMaxNumberText = 32;
char* put_number(char* p, double v);
// Parses a number atom (also "inf", "-inf", "nan"); false when not a number.
bool parse_number(std::string_view text, double& out);
// Its exact path for short decimals: true, with the double from_chars gives,
// for "[-]digits[.digits][e[+-]digits]" of at most 19 significant digits
// that make at most 2^53, times a power of ten up to 10^±22; false (out
// untouched) for anything else, which from_chars reads.
bool exact_decimal(const char* begin, const char* end, double& out);

}  // namespace gp
