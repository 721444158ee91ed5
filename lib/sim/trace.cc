#include "sim/trace.hpp"

#include <cmath>

#include "gp/sexpr.hpp"

namespace sim {

using gp::append_number;
using gp::Sexp;

size_t Trace::main_index() const {
	for (size_t i = 0; i < shapes.size(); i++)
		if (shapes[i].body == main) return i;
	return 0;
}

void write_trace(std::string& out, const Trace& t) {
	out += "(trace (id " + t.id + ") (character " + t.character + ") (fitness ";
	append_number(out, t.fitness);
	out += ") (dt ";
	append_number(out, t.dt);
	out += ')';
	if (!t.main.empty()) out += " (main " + t.main + ')';
	if (t.water) {
		out += " (water ";
		if (std::isinf(t.surface)) out += "infinite";
		else append_number(out, t.surface);
		out += ')';
	}
	if (t.generation > 0) out += " (generation " + std::to_string(t.generation) + ')';
	if (t.phi != 0) out += " (phi ", append_number(out, t.phi), out += ')';
	if (!t.term_names.empty()) {
		out += " (terms";
		for (const std::string& n : t.term_names) out += ' ' + n;
		out += ')';
	}
	if (!t.sets.empty()) {
		out += " (sets";
		for (const std::string& n : t.sets) out += ' ' + n;
		out += ')';
	}
	out += " (bodies";
	for (const Shape& s : t.shapes) {
		out += " (" + s.body + (s.kind == Shape::Box ? " box" : " sphere");
		int n = s.kind == Shape::Box ? 3 : 1;
		for (int i = 0; i < n; i++) out += ' ', append_number(out, s.size[i]);
		out += ')';
	}
	out += "))\n";
	for (const TraceFrame& f : t.frames) {
		out += "(frame " + std::to_string(f.step) + " (test " + std::to_string(f.test) + ") (driver " +
		       std::to_string(f.driver) + ")";
		if (f.blend != 0) out += " (blend ", append_number(out, f.blend), out += ')';
		if (!f.terms.empty()) {
			out += " (terms";
			for (double v : f.terms) out += ' ', append_number(out, v);
			out += ')';
		}
		for (size_t i = 0; i < f.poses.size() && i < t.shapes.size(); i++) {
			out += " (" + t.shapes[i].body;
			for (double v : f.poses[i].pos) out += ' ', append_number(out, v);
			for (double v : f.poses[i].quat) out += ' ', append_number(out, v);
			out += ')';
		}
		out += ")\n";
	}
}

Trace read_trace(const std::string& text, const std::string& source) {
	gp::Reader r(text, source);
	Trace t;
	Sexp s;
	if (!r.next(s) || s.head() != "trace") throw gp::InputError(source, 1, 1, "not a trace: expected (trace ...)");
	if (auto* f = s.find("id")) t.id = gp::atom_at(*f, 1, source);
	if (auto* f = s.find("character")) t.character = gp::atom_at(*f, 1, source);
	if (auto* f = s.find("fitness")) t.fitness = gp::number_at(*f, 1, source);
	if (auto* f = s.find("dt")) t.dt = gp::number_at(*f, 1, source);
	if (auto* f = s.find("main")) t.main = gp::atom_at(*f, 1, source);
	if (auto* f = s.find("water")) {
		t.water = true;
		if (f->items.size() == 2 && f->items[1].is_atom() && f->items[1].atom == "infinite") t.surface = HUGE_VAL;
		else t.surface = gp::number_at(*f, 1, source);
	}
	if (auto* f = s.find("generation")) t.generation = int(gp::number_at(*f, 1, source));
	if (auto* f = s.find("phi")) t.phi = gp::number_at(*f, 1, source);
	if (auto* f = s.find("terms"))
		for (size_t i = 1; i < f->items.size(); i++) t.term_names.push_back(gp::atom_at(*f, i, source));
	if (auto* f = s.find("sets"))
		for (size_t i = 1; i < f->items.size(); i++) t.sets.push_back(gp::atom_at(*f, i, source));
	const Sexp* bodies = s.find("bodies");
	if (!bodies) throw gp::InputError(source, s.line, s.col, "trace has no (bodies ...)");
	for (size_t i = 1; i < bodies->items.size(); i++) {
		const Sexp& b = bodies->items[i];
		Shape sh;
		sh.body = gp::atom_at(b, 0, source);
		std::string kind = gp::atom_at(b, 1, source);
		if (kind == "box") {
			for (int k = 0; k < 3; k++) sh.size[k] = gp::number_at(b, 2 + k, source);
		} else if (kind == "sphere") {
			sh.kind = Shape::Sphere;
			sh.size[0] = sh.size[1] = sh.size[2] = gp::number_at(b, 2, source);
		} else {
			throw gp::InputError(source, b.line, b.col, "unknown shape '" + kind + "'");
		}
		t.shapes.push_back(sh);
	}
	while (r.next(s)) {
		if (s.head() != "frame") throw gp::InputError(source, s.line, s.col, "expected (frame ...)");
		TraceFrame f;
		f.step = long(gp::number_at(s, 1, source));
		for (size_t i = 2; i < s.items.size(); i++) {
			const Sexp& e = s.items[i];
			const std::string& h = e.head();
			if (h == "test") f.test = int(gp::number_at(e, 1, source));
			else if (h == "driver") f.driver = int(gp::number_at(e, 1, source));
			else if (h == "blend") f.blend = gp::number_at(e, 1, source);
			else if (h == "terms") {
				for (size_t k = 1; k < e.items.size(); k++) f.terms.push_back(gp::number_at(e, k, source));
				if (f.terms.size() != t.term_names.size())
					throw gp::InputError(source, e.line, e.col,
					                     "frame has " + std::to_string(f.terms.size()) + " terms, header names " +
					                         std::to_string(t.term_names.size()));
			} else {
				Pose p;
				for (int k = 0; k < 3; k++) p.pos[k] = gp::number_at(e, 1 + k, source);
				for (int k = 0; k < 4; k++) p.quat[k] = gp::number_at(e, 4 + k, source);
				f.poses.push_back(p);
			}
		}
		if (f.poses.size() != t.shapes.size())
			throw gp::InputError(source, s.line, s.col,
			                     "frame has " + std::to_string(f.poses.size()) + " bodies, header has " +
			                         std::to_string(t.shapes.size()));
		t.frames.push_back(std::move(f));
	}
	return t;
}

}  // namespace sim
