#include "gp/generations.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <string_view>
#include <unistd.h>

#include "gp/records.hpp"
#include "gp/sexpr.hpp"

namespace gp {

namespace {

const char kEnd[] = "; end generation ";
const size_t kEndSize = sizeof kEnd - 1;

long count_lines(const std::string& s, size_t from, size_t to) {
	long n = 0;
	for (const char* p = s.data() + from; (p = static_cast<const char*>(std::memchr(p, '\n', s.data() + to - p)));) {
		n++;
		p++;
	}
	return n;
}

// Whether s[from, to) holds only white space and ; comments.
bool blank(const std::string& s, size_t from, size_t to) {
	bool comment = false;
	for (size_t i = from; i < to; i++) {
		char c = s[i];
		if (comment) {
			if (c == '\n') comment = false;
		} else if (c == ';') {
			comment = true;
		} else if (c != ' ' && c != '\t' && c != '\n' && c != '\r' && c != '\f' && c != '\v') {
			return false;
		}
	}
	return true;
}

}  // namespace

GenerationReader::GenerationReader(int fd, std::string source) : fd_(fd), source_(std::move(source)) {}

bool GenerationReader::fill() {
	if (eof_) return false;
	// buf_ is room, end_ what holds text: the room is made (and zeroed)
	// only when it grows, not at every read.
	if (start_ > 0 && start_ >= end_ / 2) {
		std::memmove(&buf_[0], buf_.data() + start_, end_ - start_);
		end_ -= start_;
		scan_ -= start_;
		start_ = 0;
	}
	if (buf_.size() - end_ < (1 << 16)) buf_.resize(std::max(end_ + (1 << 16), 2 * buf_.size()));
	for (;;) {
		ssize_t n = ::read(fd_, &buf_[end_], buf_.size() - end_);
		if (n < 0 && errno == EINTR) continue;
		if (n < 0) throw std::runtime_error(source_ + ": read error: " + std::strerror(errno));
		end_ += size_t(n);
		if (n == 0) eof_ = true;
		else if (!arrived_) arrived_ = true, first_bytes_ = std::chrono::steady_clock::now();
		return n > 0;
	}
}

bool GenerationReader::next(GenerationText& out) {
	for (;;) {
		const std::string_view text(buf_.data(), end_);
		// An end line starts a line: at start_ or after a newline.
		size_t at = std::string::npos;
		while (scan_ < end_) {
			// Records hold no ';' outside comments: memchr passes them at
			// memory speed, and each ';' is compared with the end line.
			size_t p = std::string::npos;
			for (const char* q = buf_.data() + scan_, *e = buf_.data() + end_;
			     (q = static_cast<const char*>(std::memchr(q, ';', size_t(e - q))));) {
				if (size_t(e - q) < kEndSize) break;
				if (std::memcmp(q, kEnd, kEndSize) == 0) {
					p = size_t(q - buf_.data());
					break;
				}
				q++;
			}
			if (p == std::string::npos) {
				// Keep looking from where a split end line could begin.
				scan_ = end_ > kEndSize ? std::max(scan_, end_ - kEndSize) : scan_;
				break;
			}
			if (p == start_ || buf_[p - 1] == '\n') {
				at = p;
				break;
			}
			scan_ = p + 1;
		}
		size_t eol = at == std::string::npos ? std::string::npos : text.find('\n', at);
		if (eol != std::string::npos) {
			long lines = count_lines(buf_, start_, at);
			std::string num(text.substr(at + kEndSize, eol - at - kEndSize));
			if (!num.empty() && num.back() == '\r') num.pop_back();
			long g = 0;
			bool ok = !num.empty() && num.size() < 10;
			for (char c : num) ok = ok && c >= '0' && c <= '9', g = g * 10 + (c - '0');
			if (!ok || g < 1)
				throw InputError(source_, int(line_ + lines), 1,
				                 "the end of a generation names no generation: '" + std::string(text.substr(at, eol - at)) + "'");
			out.text.assign(buf_, start_, at - start_);
			out.generation = int(g);
			out.first_line = line_;
			out.arrived = first_bytes_;
			line_ += lines + 1;
			start_ = scan_ = eol + 1;
			arrived_ = start_ < end_;
			if (arrived_) first_bytes_ = std::chrono::steady_clock::now();
			return true;
		}
		if (!fill()) {
			if (blank(buf_, start_, end_)) return false;
			long lines = count_lines(buf_, start_, end_);
			throw InputError(source_, int(line_ + lines), 1,
			                 "the stream ends inside a generation: no '; end generation N' line after its records");
		}
	}
}

bool crowding_generation(const Config& cfg, int g) {
	return cfg.flag("crowding") && g > 1 && g <= cfg.integer("crowdGenerations");
}

std::string generation_end(int g) { return kEnd + std::to_string(g) + "\n"; }

std::vector<Individual> read_generation(GenerationText& g, const std::string& source, const Problem& p,
                                        const Config& cfg, bool unique_ids, int keep_ctl_text, bool share_repeats,
                                        std::vector<size_t>* order) {
	// Lines counted from the generation's first in the stream, so every
	// place the reader names (a record's, an error's, one an error quotes)
	// is the whole stream's.
	std::vector<Individual> pop;
	read_generation_into(pop, g, source, p, cfg, unique_ids, keep_ctl_text, share_repeats, order);
	return pop;
}

void read_generation_into(std::vector<Individual>& pop, GenerationText& g, const std::string& source,
                          const Problem& p, const Config& cfg, bool unique_ids, int keep_ctl_text,
                          bool share_repeats, std::vector<size_t>* order) {
	parse_population_into(pop, std::move(g.text), source, p.nodes(), int(cfg.integer("nodeLimit")), keep_ctl_text,
	                      share_repeats, int(g.first_line), order);
	check_records(pop, p, cfg, source, unique_ids);
}

}  // namespace gp
