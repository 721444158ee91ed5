// A stream of generations: the records of one generation, then a line
//   ; end generation G
// then the next generation's records, and so on (gp-stream(5)).  The line is
// a comment to any reader of records, so the whole stream is still a stream
// of records; the serving tools (gp-sim, gp-select, gp-breed --serve) read
// it a generation at a time and answer each before reading the next.
#pragma once
#include <chrono>
#include <string>
#include <vector>

#include "gp/config.hpp"
#include "gp/individual.hpp"
#include "gp/problem.hpp"

namespace gp {

// One generation's text as it came: its records, the generation its end
// line names, the stream line its text starts on (a reader counts its lines
// from there, so that they are the stream's), and when its first bytes came
// (so a reader can time the writer's work).
struct GenerationText {
	std::string text;
	int generation = 0;
	long first_line = 1;
	std::chrono::steady_clock::time_point arrived;
};

class GenerationReader {
public:
	// Reads file descriptor fd, naming it `source` in errors.
	explicit GenerationReader(int fd, std::string source = "<stdin>");
	// The next generation; false at the end of the stream (nothing but
	// white space and comments after the last end line).  Input that ends
	// inside a generation, and an end line that names no generation, are
	// refused at their line.
	bool next(GenerationText& out);
	const std::string& source() const { return source_; }

private:
	bool fill();  // reads more input; false at its end
	int fd_;
	std::string source_;
	std::string buf_;   // room; its text is buf_[0, end_)
	size_t end_ = 0;
	size_t start_ = 0;  // where the unread text begins in buf_
	size_t scan_ = 0;   // where to look for the next end line
	long line_ = 1;     // the stream line at start_
	bool eof_ = false;
	bool arrived_ = false;
	std::chrono::steady_clock::time_point first_bytes_;
};

// Whether generation g is made by deterministic crowding (the crowding
// key, from generation 2 to crowdGenerations) rather than by selection.
bool crowding_generation(const Config& cfg, int g);

// The line that ends generation g, with its newline.
std::string generation_end(int g);
// A generation's records, read and checked as read_records does, errors and
// records placed at their lines in the whole stream (g.text is consumed);
// keep_ctl_text, share_repeats and order as for parse_population.
std::vector<Individual> read_generation(GenerationText& g, const std::string& source, const Problem& p,
                                        const Config& cfg, bool unique_ids, int keep_ctl_text = 0,
                                        bool share_repeats = false, std::vector<size_t>* order = nullptr);
// The same into pop, its records' room reused (parse_population_into): a
// serving tool keeps one vector for the whole stream.
void read_generation_into(std::vector<Individual>& pop, GenerationText& g, const std::string& source,
                          const Problem& p, const Config& cfg, bool unique_ids, int keep_ctl_text = 0,
                          bool share_repeats = false, std::vector<size_t>* order = nullptr);

}  // namespace gp
