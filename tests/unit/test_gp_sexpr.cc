// The S-expression reader and writer, its field readers, and number printing
// (lib/gp/sexpr.cc).
#include <gtest/gtest.h>

#include <cfloat>
#include <cstdio>
#include <charconv>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "gp_fixture.hpp"
#include "gp/rng.hpp"
#include "gp/sexpr.hpp"

using namespace gp;


// ---------------------------------------------------------------------------
// Reading

TEST(SexprRead, AnyWhitespaceSeparatesAtoms) {
	auto all = parse_all(" \t(a\tb\r\n  c)\f\v(d)\n", "t");
	ASSERT_EQ(all.size(), 2u);
	ASSERT_TRUE(all[0].is_list);
	ASSERT_EQ(all[0].items.size(), 3u);
	EXPECT_EQ(all[0].items[0].atom, "a");
	EXPECT_EQ(all[0].items[1].atom, "b");
	EXPECT_EQ(all[0].items[2].atom, "c");
	EXPECT_EQ(to_string(all[1]), "(d)");
}

TEST(SexprRead, CommentsRunToTheEndOfTheLine) {
	auto all = parse_all("; a header (not read\n(a ; inside (also not read\n b) ; after\n;last", "t");
	ASSERT_EQ(all.size(), 1u);
	EXPECT_EQ(to_string(all[0]), "(a b)");
}

TEST(SexprRead, AtomsTouchingParenthesesAndComments) {
	auto all = parse_all("(a(b)c;x\nd)", "t");
	ASSERT_EQ(all.size(), 1u);
	EXPECT_EQ(to_string(all[0]), "(a (b) c d)");
}

TEST(SexprRead, EmptyInputAndEmptyList) {
	EXPECT_TRUE(parse_all("", "t").empty());
	EXPECT_TRUE(parse_all("  ; only a comment\n\n", "t").empty());
	auto all = parse_all("()", "t");
	ASSERT_EQ(all.size(), 1u);
	EXPECT_TRUE(all[0].is_list);
	EXPECT_TRUE(all[0].items.empty());
	EXPECT_EQ(all[0].head(), "");
}

TEST(SexprRead, PositionsAreLineAndColumn) {
	auto all = parse_all("\n  (a\n\tbb (c))", "t");
	ASSERT_EQ(all.size(), 1u);
	const Sexp& l = all[0];
	EXPECT_EQ(l.line, 2);
	EXPECT_EQ(l.col, 3);
	EXPECT_EQ(l.items[0].line, 2);
	EXPECT_EQ(l.items[0].col, 4);
	EXPECT_EQ(l.items[1].line, 3);
	EXPECT_EQ(l.items[1].col, 2);
	EXPECT_EQ(l.items[2].line, 3);
	EXPECT_EQ(l.items[2].col, 5);
}

TEST(SexprRead, QuotedAtomsKeepSpacesDelimitersAndQuotes) {
	std::string text = R"((name "two words" "semi;colon" "paren(" "esc\"aped" ""))";
	auto all = parse_all(text, "t");
	ASSERT_EQ(all.size(), 1u);
	ASSERT_EQ(all[0].items.size(), 6u);
	EXPECT_EQ(all[0].items[1].atom, "\"two words\"");
	EXPECT_EQ(all[0].items[2].atom, "\"semi;colon\"");
	EXPECT_EQ(all[0].items[3].atom, "\"paren(\"");
	EXPECT_EQ(all[0].items[4].atom, "\"esc\\\"aped\"");
	EXPECT_EQ(all[0].items[5].atom, "\"\"");
	EXPECT_EQ(to_string(all[0]), text);
}

TEST(SexprRead, HeadAndFind) {
	auto all = parse_all("(ind (id a) (gen 2) (id b))", "t");
	const Sexp& s = all[0];
	EXPECT_EQ(s.head(), "ind");
	ASSERT_NE(s.find("gen"), nullptr);
	EXPECT_EQ(s.find("gen")->items[1].atom, "2");
	EXPECT_EQ(s.find("id")->items[1].atom, "a");  // the first one
	EXPECT_EQ(s.find("ind"), nullptr);             // the head is not a field
	EXPECT_EQ(s.find("nothing"), nullptr);
}

TEST(SexprRead, TokensOneByOne) {
	Reader r("(a \"b c\")", "t");
	Token t = r.peek_token();
	EXPECT_EQ(t.kind, Token::Open);
	t = r.next_token();
	EXPECT_EQ(t.kind, Token::Open);
	t = r.next_token();
	EXPECT_EQ(t.kind, Token::Atom);
	EXPECT_EQ(t.text, "a");
	EXPECT_EQ(r.peek_token().text, "\"b c\"");
	t = r.next_token();
	EXPECT_EQ(t.text, "\"b c\"");
	EXPECT_EQ(t.col, 4);
	EXPECT_EQ(r.next_token().kind, Token::Close);
	EXPECT_EQ(r.next_token().kind, Token::End);
	EXPECT_EQ(r.next_token().kind, Token::End);
}

// atom_end, eight characters a step, ends an atom exactly where a test of
// each character in turn does: every byte value at every place of texts
// of every length up to 20 (so the last step is a short one too), after
// the atom's characters.
TEST(SexprRead, AtomEndIsTheFirstDelimiter) {
	auto one_by_one = [](const char* p, const char* e) {
		while (p < e && !char_class.delimiter[static_cast<unsigned char>(*p)]) p++;
		return p;
	};
	int checked = 0;
	for (size_t size = 0; size <= 20; size++)
		for (size_t at = 0; at < size; at++)
			for (int c = 0; c < 256; c++) {
				// Atom characters around one byte c at place at: letters,
				// high bytes and control characters that end no atom.
				std::string text;
				for (size_t i = 0; i < size; i++) text += "ab\x01\x80z9\x7f\x1f"[i % 8];
				text[at] = char(c);
				const char* b = text.data();
				const char* e = b + text.size();
				ASSERT_EQ(atom_end(b, e) - b, one_by_one(b, e) - b) << "byte " << c << " at " << at << " of " << size;
				checked++;
			}
	EXPECT_GT(checked, 50000);
	// Each delimiter, and the end.
	for (const char* t : {"abcdefghij(", "abcdefghij)", "abcdefghij;", "abcdefghij ", "abcdefghij\t", "abcdefghij\n",
	                      "abcdefghij\r", "abcdefghij\f", "abcdefghij\v", "abcdefghij"}) {
		std::string text(t);
		EXPECT_EQ(atom_end(text.data(), text.data() + text.size()) - text.data(), 10) << t;
	}
}

// ---------------------------------------------------------------------------
// Errors name the place

TEST(SexprErrors, UnclosedListNamesTheEndAndTheOpening) {
	auto e = error_of([] { parse_all("(a\n  (b c)\n", "in.sx"); });
	EXPECT_EQ(e.where(), "in.sx:3:1");
	EXPECT_TRUE(contains(e.what(), "'(' opened at 1:1 is not closed")) << e.what();
}

TEST(SexprErrors, UnclosedInnerListNamesTheInnermostOpening) {
	auto e = error_of([] { parse_all("(a (b\n (c)", "in.sx"); });
	EXPECT_EQ(e.line, 2);
	EXPECT_EQ(e.col, 5);
	EXPECT_TRUE(contains(e.what(), "opened at 1:4")) << e.what();
}

TEST(SexprErrors, StrayCloseParenthesis) {
	auto e = error_of([] { parse_all("(a b)\n  (c) )", "in.sx"); });
	EXPECT_EQ(e.where(), "in.sx:2:7");
	EXPECT_TRUE(contains(e.what(), "unexpected ')'")) << e.what();
}

TEST(SexprErrors, UnterminatedStringAtEndOfInput) {
	auto e = error_of([] { parse_all("(a\n  \"bc", "in.sx"); });
	EXPECT_EQ(e.where(), "in.sx:2:3");
	EXPECT_TRUE(contains(e.what(), "unterminated string")) << e.what();
}

TEST(SexprErrors, StringsEndAtTheEndOfTheLine) {
	auto e = error_of([] { parse_all("(a \"b\nc\")", "in.sx"); });
	EXPECT_EQ(e.line, 1);
	EXPECT_EQ(e.col, 4);
	EXPECT_TRUE(contains(e.what(), "unterminated string")) << e.what();
}

TEST(SexprErrors, BackslashBeforeNewlineDoesNotContinueAString) {
	// Otherwise the string would swallow the newline and every later line
	// number would be off by one.
	auto e = error_of([] { parse_all("(a \"b\\\nc\")", "in.sx"); });
	EXPECT_EQ(e.line, 1);
	EXPECT_EQ(e.col, 4);
	EXPECT_TRUE(contains(e.what(), "unterminated string")) << e.what();
}

TEST(SexprErrors, WhereWithoutAPlace) {
	EXPECT_EQ(InputError("file.sx", 0, 0, "m").where(), "file.sx");
	EXPECT_EQ(InputError("file.sx", 7, 3, "m").where(), "file.sx:7:3");
}

TEST(SexprErrors, ReadFileNamesAMissingFile) {
	auto e = error_of([] { read_file("/nonexistent/dir/file.sx"); });
	EXPECT_EQ(e.source, "/nonexistent/dir/file.sx");
	EXPECT_EQ(e.line, 0);
}

TEST(SexprFields, AtomAndNumberAtTheirIndex) {
	Sexp s = parse_all("(body pelvis 1.5 inf (x))", "c.sx")[0];
	EXPECT_EQ(atom_at(s, 1, "c.sx"), "pelvis");
	EXPECT_EQ(number_at(s, 2, "c.sx"), 1.5);
	EXPECT_TRUE(std::isinf(number_at(s, 3, "c.sx")));
}

TEST(SexprFields, MissingListOrNonNumberIsRefusedAtTheForm) {
	Sexp s = parse_all("\n  (body pelvis (x))", "c.sx")[0];
	auto e = error_of([&] { atom_at(s, 2, "c.sx", "a body name"); });
	EXPECT_EQ(e.where(), "c.sx:2:3");
	EXPECT_STREQ(e.what(), "expected a body name in (body ...)");
	EXPECT_STREQ(error_of([&] { atom_at(s, 3, "c.sx"); }).what(), "expected a name in (body ...)");
	EXPECT_STREQ(error_of([&] { number_at(s, 1, "c.sx"); }).what(), "expected a number in (body ...)");
	EXPECT_EQ(error_of([&] { number_at(s, 5, "c.sx"); }).where(), "c.sx:2:3");
}

// ---------------------------------------------------------------------------
// Deep nesting: reading, writing, copying and freeing use no recursion.

TEST(SexprDeep, TwoHundredThousandNestedLists) {
	const int depth = 200000;
	std::string text(depth, '(');
	text += "a";
	text.append(depth, ')');
	std::vector<Sexp> all = parse_all(text, "deep");
	ASSERT_EQ(all.size(), 1u);
	const Sexp* s = &all[0];
	int levels = 0;
	while (s->is_list) {
		ASSERT_EQ(s->items.size(), 1u);
		s = &s->items[0];
		levels++;
	}
	EXPECT_EQ(levels, depth);
	EXPECT_EQ(s->atom, "a");
	EXPECT_EQ(to_string(all[0]), text);
	Sexp copy = all[0];
	Sexp assigned;
	assigned = copy;
	EXPECT_EQ(to_string(assigned).size(), text.size());
	assigned = std::move(copy);
	all.clear();
}

TEST(SexprDeep, UnclosedDeepNesting) {
	std::string text(200000, '(');
	auto e = error_of([&] { parse_all(text, "deep"); });
	EXPECT_EQ(e.line, 1);
	EXPECT_EQ(e.col, 200001);
	EXPECT_TRUE(contains(e.what(), "opened at 1:200000")) << e.what();
}

TEST(SexprDeep, WideListsToo) {
	std::string text = "(";
	for (int i = 0; i < 100000; i++) text += "(x) ";
	text += ")";
	auto all = parse_all(text, "wide");
	ASSERT_EQ(all[0].items.size(), 100000u);
}

// ---------------------------------------------------------------------------
// Numbers

// What the number writer must give for V: a whole number below 1e5 as an
// integer, anything else as std::to_chars's shortest form, zero as "0".
static std::string charconv_text(double v) {
	char buf[64];
	if (v == 0) return "0";
	long whole = long(v);
	bool integral = v > -1e5 && v < 1e5 && double(whole) == v;
	char* end = integral ? std::to_chars(buf, buf + sizeof buf, whole).ptr : std::to_chars(buf, buf + sizeof buf, v).ptr;
	return std::string(buf, end);
}

TEST(Numbers, RandomDoublesRoundTripBitForBit) {
	Rng rng(12345);
	for (int i = 0; i < 100000; i++) {
		uint64_t b = rng.next();
		double v;
		std::memcpy(&v, &b, sizeof v);
		if (!std::isfinite(v) || v == 0) continue;
		std::string s = format_number(v);
		double back;
		ASSERT_TRUE(parse_number(s, back)) << s;
		ASSERT_EQ(bits(back), bits(v)) << s;
	}
	for (int i = 0; i < 10000; i++) {
		double v = rng.normal(0, 1000);
		double back;
		ASSERT_TRUE(parse_number(format_number(v), back));
		ASSERT_EQ(bits(back), bits(v));
	}
}

TEST(Numbers, ShortestForms) {
	EXPECT_EQ(format_number(0.1), "0.1");
	EXPECT_EQ(format_number(1), "1");
	EXPECT_EQ(format_number(-2.5), "-2.5");
	EXPECT_EQ(format_number(0.1 + 0.2), "0.30000000000000004");
	double v;
	ASSERT_TRUE(parse_number(format_number(1e300), v));
	EXPECT_EQ(v, 1e300);
	ASSERT_TRUE(parse_number(format_number(-1e-300), v));
	EXPECT_EQ(v, -1e-300);
	ASSERT_TRUE(parse_number(format_number(DBL_MAX), v));
	EXPECT_EQ(v, DBL_MAX);
}

TEST(Numbers, SubnormalsRoundTrip) {
	for (double v : {4.9406564584124654e-324, -4.9406564584124654e-324, DBL_MIN / 3, DBL_MIN * (1 - DBL_EPSILON),
	                 DBL_MIN}) {
		ASSERT_TRUE(v != 0);
		double back;
		ASSERT_TRUE(parse_number(format_number(v), back)) << format_number(v);
		EXPECT_EQ(bits(back), bits(v)) << format_number(v);
	}
}

TEST(Numbers, NegativeZeroPrintsAsZero) {
	EXPECT_EQ(format_number(-0.0), "0");
	EXPECT_EQ(format_number(0.0), "0");
}

TEST(Numbers, NonFiniteWords) {
	EXPECT_EQ(format_number(INFINITY), "inf");
	EXPECT_EQ(format_number(-INFINITY), "-inf");
	EXPECT_EQ(format_number(NAN), "nan");
	double v;
	ASSERT_TRUE(parse_number("inf", v));
	EXPECT_EQ(v, INFINITY);
	ASSERT_TRUE(parse_number("+inf", v));
	EXPECT_EQ(v, INFINITY);
	ASSERT_TRUE(parse_number("-inf", v));
	EXPECT_EQ(v, -INFINITY);
	ASSERT_TRUE(parse_number("nan", v));
	EXPECT_TRUE(std::isnan(v));
}

TEST(Numbers, ParseAcceptsAndRejects) {
	double v;
	EXPECT_TRUE(parse_number("+1.5", v));
	EXPECT_EQ(v, 1.5);
	EXPECT_TRUE(parse_number("1e3", v));
	EXPECT_EQ(v, 1000);
	EXPECT_TRUE(parse_number("-.5", v));
	EXPECT_EQ(v, -0.5);
	for (const char* bad : {"", "+", "-", "1x", "x1", "abc", " 1", "1 ", "--1", "+-1", "-+1", "1e", "0x10", "1,5"})
		EXPECT_FALSE(parse_number(bad, v)) << "'" << bad << "'";
}

// The writer's own path for whole numbers gives the digits of the shortest
// form (std::to_chars) for every one, and the reader's own path for digit
// strings the double std::from_chars gives, leading zeros and all.
TEST(Numbers, WholeNumbersAsTheShortestFormWritesThem) {
	auto shortest = [](double v) {
		char buf[64];
		return std::string(buf, std::to_chars(buf, buf + sizeof buf, v).ptr);
	};
	for (long n = -120000; n <= 120000; n++) ASSERT_EQ(format_number(double(n)), shortest(double(n))) << n;
	for (double v : {1e5, 1e6, 1e15, 1e16, -1e5, 99999.5, 123456789.0, 4503599627370496.0})
		EXPECT_EQ(format_number(v), shortest(v)) << v;
	char buf[kMaxNumberText + 1];
	for (double v : {-1.2345678901234567e-308, -DBL_MAX, -DBL_MIN, -5e-324}) {
		char* end = put_number(buf, v);
		EXPECT_LE(size_t(end - buf), kMaxNumberText);
		EXPECT_EQ(std::string(buf, end), shortest(v));
	}
}

TEST(Numbers, DigitStringsReadAsFromCharsReadsThem) {
	Rng rng(5, 1, "digits", "test");
	for (int i = 0; i < 20000; i++) {
		int len = 1 + int(rng.below(17));
		std::string s;
		for (int k = 0; k < len; k++) s += char('0' + rng.below(10));
		double got, want;
		ASSERT_TRUE(parse_number(s, got)) << s;
		std::from_chars(s.data(), s.data() + s.size(), want);
		ASSERT_EQ(std::memcmp(&got, &want, sizeof got), 0) << s;
	}
}

// The exact path for short decimals (exact_decimal) gives the double
// std::from_chars gives, and parse_number accepts exactly what from_chars
// accepts, over the shortest forms of random doubles, their 15- and
// 17-digit forms, and random decimal strings with points, signs and
// exponents; the path itself serves the short ones.
TEST(Numbers, ShortDecimalsReadAsFromCharsReadsThem) {
	auto same = [](const std::string& s, long& fast) {
		const char* b = s.data();
		const char* e = b + s.size();
		double want = 0, got = 0;
		auto r = std::from_chars(b, e, want);
		bool ok = r.ec == std::errc() && r.ptr == e;
		double direct;
		if (exact_decimal(b, e, direct)) {
			fast++;
			ASSERT_TRUE(ok) << s;
			ASSERT_EQ(std::memcmp(&direct, &want, sizeof want), 0) << s;
		}
		if (s[0] == '+' || s[0] == 'i' || s[0] == 'I' || s[0] == 'n' || s[0] == 'N') return;
		ASSERT_EQ(parse_number(s, got), ok) << s;
		if (ok) {
			ASSERT_EQ(std::memcmp(&got, &want, sizeof want), 0) << s;
		}
	};
	Rng rng(11, 1, "decimals", "test");
	long fast = 0, tried = 0;
	char buf[64];
	for (int i = 0; i < 100000; i++) {
		uint64_t u = rng.next();
		double v;
		std::memcpy(&v, &u, sizeof v);
		if (i % 2) v = rng.normal(0, 1) * std::pow(10.0, double(int(rng.below(40)) - 20));
		if (!std::isfinite(v)) continue;
		for (const char* fmt : {"%.15g", "%.17g", "%.3e", "%.6f"}) {
			std::snprintf(buf, sizeof buf, fmt, v);
			same(buf, fast), tried++;
		}
		same(std::string(buf, std::to_chars(buf, buf + sizeof buf, v).ptr), fast), tried++;
	}
	const char alphabet[] = "0123456789012345678901234567890123456789..--+eE";
	for (int i = 0; i < 200000; i++) {
		int len = 1 + int(rng.below(24));
		std::string s;
		for (int k = 0; k < len; k++) s += alphabet[rng.below(sizeof alphabet - 1)];
		same(s, fast), tried++;
	}
	for (const char* s : {"0", "-0", "-0.0", "0.", ".5", "5.", "-.5", "9007199254740992", "9007199254740993",
	                      "1e22", "1e23", "1e-22", "1e-23", "123456789012345678e-5", "1234567890123456789",
	                      "0.000000000000000000000000001", "4.9406564584124654e-324", "1.7976931348623157e308",
	                      "8.4665", "-11.681443489504302", "2.635312978000001", "1e", "1e+", "e5", ".", "-", "1e5x"})
		same(s, fast), tried++;
	EXPECT_GT(fast, tried / 4);
	double v = 0;
	EXPECT_TRUE(exact_decimal("8.4665", "8.4665" + 6, v));
	EXPECT_EQ(v, 8.4665);
	EXPECT_TRUE(exact_decimal("-2.5e-3", "-2.5e-3" + 7, v));
	EXPECT_EQ(v, -2.5e-3);
	EXPECT_FALSE(exact_decimal("9007199254740993", "9007199254740993" + 16, v));  // > 2^53: from_chars's
}

TEST(Numbers, WrittenAgainTheSameAsTheFirstTime) {
	// put_number keeps the forms it made: a value written again, after
	// others that take its place, has the text std::to_chars gives it.
	Rng rng(777);
	std::vector<double> values;
	for (int i = 0; i < 5000; i++) {
		uint64_t b = rng.next();
		double v;
		std::memcpy(&v, &b, sizeof v);
		if (std::isfinite(v)) values.push_back(v);
		values.push_back(rng.normal(0, 100));
	}
	for (int round = 0; round < 3; round++)
		for (size_t i = 0; i < values.size(); i++) {
			double v = values[(i * 7919 + size_t(round) * 13) % values.size()];
			char got[kMaxNumberText];
			size_t n = size_t(put_number(got, v) - got);
			ASSERT_EQ(std::string(got, n), charconv_text(v)) << v;
		}
}

// A number and its negation: written as the shortest form std::to_chars
// gives each, and read back as std::from_chars reads each, in any order and
// after any others (the writer keeps a magnitude's form for both signs, the
// reader the last long form it read), over a million random doubles.
TEST(Numbers, BothSignsWrittenAndReadAsAlone) {
	Rng rng(4242, 1, "signs", "test");
	char got[kMaxNumberText];
	long pairs = 0;
	for (int i = 0; i < 1000000; i++) {
		double v;
		if (i % 3 == 0) {
			uint64_t u = rng.next();
			std::memcpy(&v, &u, sizeof v);
			if (!std::isfinite(v)) continue;
		} else {
			v = rng.normal(0, 1) * std::pow(10.0, double(int(rng.below(30)) - 15));
		}
		for (double w : {v, -v, v, -v}) {
			if (rng.chance(0.1)) w = rng.normal(0, 50);  // another in between
			size_t n = size_t(put_number(got, w) - got);
			std::string want = charconv_text(w);
			ASSERT_EQ(std::string(got, n), want) << w;
			double back, from;
			ASSERT_TRUE(parse_number(want, back)) << want;
			std::from_chars(want.data(), want.data() + want.size(), from);
			ASSERT_EQ(std::memcmp(&back, &from, sizeof back), 0) << want;
		}
		pairs++;
	}
	EXPECT_GT(pairs, 900000);
	// Read as alone after a long form of the other sign, and refused alike.
	double a, b;
	ASSERT_TRUE(parse_number("-11.681443489504302", a));
	ASSERT_TRUE(parse_number("11.681443489504302", b));
	EXPECT_EQ(b, -a);
	EXPECT_FALSE(parse_number("--11.681443489504302", b));
	EXPECT_FALSE(parse_number("+-11.681443489504302", b));
	EXPECT_FALSE(parse_number("11.681443489504302x", b));
}
