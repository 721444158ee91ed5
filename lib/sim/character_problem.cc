#include "sim/character_problem.hpp"

#include "sim/blend.hpp"

#include <ode/ode.h>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include <algorithm>
#include <cmath>
#include <mutex>

namespace sim {

// dWorldQuickStep draws from ODE's one process-wide random state, so with
// the quick stepper evaluations take turns to stay deterministic.
static std::mutex quick_step_turn;

const char* const body_sensor_names[body_sensor_count] = {"pitch",      "roll",    "yaw",      "pitch-rate",
                                                          "roll-rate", "forward", "sideways", "height"};
const bool body_sensor_mirrored[body_sensor_count] = {false, true, true, false, true, false, true, false};

// Whether a record drives a blend, its two sets in sets[]: those its
// (blend ...) field names, else the character's declared sets when the
// record carries their controllers.  Throws for a blend on a character that
// declares no (stability ...) to blend by.
static bool blend_sets(const gp::Individual& ind, const CharacterSpec& spec, std::string sets[2]) {
	const StabilitySpec& st = spec.stability;
	bool blend = blend_field(ind, sets);
	if (!blend && st.declared && has_set_controllers(ind, st.sets[0])) {
		blend = true;
		sets[0] = st.sets[0], sets[1] = st.sets[1];
	}
	if (blend && !st.declared)
		throw std::runtime_error("record " + ind.id + " is a blend, but character '" + spec.name +
		                         "' declares no (stability ...) to blend by");
	return blend;
}

CharacterProblem::CharacterProblem(CharacterSpec spec, WorldSettings world, long max_steps)
    : spec_(std::move(spec)), world_(world), max_steps_(max_steps) {
	nodes_.add_standard();
	int slot = 0;
	for (const AngleSpec& a : spec_.angles) {
		if (spec_.sense_joint) nodes_.add_input("Joint", "joint", a.name, slot);
		input_names_.push_back("joint " + a.name), slot++;
	}
	contact_slot_ = slot;
	for (int b : spec_.contact_bodies) {
		if (spec_.sense_contact) nodes_.add_input("Contact", "contact", spec_.bodies[size_t(b)].name, slot);
		input_names_.push_back("contact " + spec_.bodies[size_t(b)].name), slot++;
	}
	balance_slot_ = slot;
	if (spec_.sense_balance) {
		nodes_.add_input("Balance", "balance", "x", slot);
		nodes_.add_input("Balance", "balance", "z", slot + 1);
	}
	input_names_.push_back("balance x"), input_names_.push_back("balance z"), slot += 2;
	time_slot_ = slot;
	if (spec_.sense_time) nodes_.add_input("Time", "time", "", slot);
	input_names_.push_back("time"), slot++;
	// The oscillators' clock (seconds) and phase offset (0, or the
	// symmetry's shift on the mirrored side); switched on by `Osc 1`.
	clock_slot_ = slot;
	nodes_.add_oscillator("Osc", "osc", slot);
	input_names_.push_back("clock"), input_names_.push_back("phase offset"), slot += 2;
	// A clip's targets: (clip ANGLE) reads the clip's angle for the coming step.
	if (spec_.mocap.declared) {
		const BodySpec& root = spec_.bodies[size_t(spec_.mocap.root_body >= 0 ? spec_.mocap.root_body : spec_.main_body)];
		spec_.mocap.prepare(world_.step_size, max_steps_, root.pos);
		clip_slot_ = slot;
		for (const MocapTrack& t : spec_.mocap.tracks) {
			const std::string& name = spec_.angles[size_t(t.angle)].name;
			nodes_.add_input("Clip", "clip", name, slot);
			input_names_.push_back("clip " + name), slot++;
		}
	}
	// The main body's motion: slots only, unless (sensors ... body).
	body_slot_ = slot;
	for (int k = 0; k < body_sensor_count; k++) {
		if (spec_.sense_body) nodes_.add_input("Body", "body", body_sensor_names[k], slot);
		input_names_.push_back(std::string("body ") + body_sensor_names[k]), slot++;
	}
	// The shared gait clock: (cycle sin), (cycle cos); slots only, unless
	// (sensors ... cycle).
	cycle_slot_ = slot;
	if (spec_.sense_cycle) {
		nodes_.add_input("Cycle", "cycle", "sin", slot);
		nodes_.add_input("Cycle", "cycle", "cos", slot + 1);
	}
	input_names_.push_back("cycle sin"), input_names_.push_back("cycle cos"), slot += 2;
	// A mirrored angle takes its mirror's output: no set node of its own.
	if (spec_.layout == Layout::Single)
		for (size_t k = 0; k < spec_.angles.size(); k++)
			if (!spec_.symmetry.mirrored(int(k))) nodes_.add_set("Set", "set", spec_.angles[k].name, int(k));
}

std::vector<std::string> CharacterProblem::base_controller_names() const {
	if (spec_.layout == Layout::Single) return {spec_.single_name};
	std::vector<std::string> names;
	for (size_t k = 0; k < spec_.angles.size(); k++)
		if (!spec_.symmetry.mirrored(int(k))) names.push_back(spec_.angles[k].name);
	return names;
}

std::vector<std::string> CharacterProblem::controller_names() const {
	std::vector<std::string> base = base_controller_names();
	if (!spec_.stability.declared) return base;
	std::vector<std::string> names = set_controller_names(spec_.stability.sets[0], base);
	for (const std::string& n : set_controller_names(spec_.stability.sets[1], base)) names.push_back(n);
	return names;
}

std::vector<std::string> CharacterProblem::record_controllers(const gp::Individual& ind) const {
	// The same choice as CharacterEvaluator::choose_trees.
	std::string sets[2];
	bool blend = blend_sets(ind, spec_, sets);
	std::vector<std::string> base = base_controller_names();
	if (!blend) return base;
	std::vector<std::string> names = set_controller_names(sets[0], base);
	for (const std::string& n : set_controller_names(sets[1], base)) names.push_back(n);
	return names;
}

std::unique_ptr<gp::Evaluator> CharacterProblem::make_evaluator() const {
	return std::make_unique<CharacterEvaluator>(*this);
}

gp::Score CharacterProblem::trace(const gp::Individual& ind, const gp::EvalContext& ctx, Trace* trace) const {
	CharacterEvaluator e(*this);
	if (trace) {
		trace->id = ind.id;
		trace->character = spec_.name;
		trace->dt = world_.step_size;
		trace->main = spec_.bodies[size_t(spec_.main_body)].name;
		trace->water = spec_.medium.declared;
		trace->surface = spec_.medium.surface;
		trace->generation = ctx.generation;
		trace->phi = ctx.phi();
		trace->term_names = spec_.fitness.term_names;
		trace->sets.clear();
		std::string sets[2];
		if (blend_sets(ind, spec_, sets)) trace->sets = {sets[0], sets[1]};
		trace->shapes.clear();
		trace->frames.clear();
		for (const BodySpec& b : spec_.bodies) {
			Shape s;
			s.body = b.name;
			s.kind = b.sphere ? Shape::Sphere : Shape::Box;
			std::copy(b.size, b.size + 3, s.size);
			trace->shapes.push_back(s);
		}
	}
	const MocapSpec& clip = spec_.mocap;
	if (trace && clip.declared)
		for (const Shape& s : clip.figure_shapes()) trace->shapes.push_back(s);
	gp::Score score = e.run(ind, ctx, trace, nullptr);
	if (trace) trace->fitness = score.fitness;
	// The clip's skeleton beside the character, at the time of each frame
	// (the state after its step).
	if (trace && clip.declared)
		for (TraceFrame& f : trace->frames) clip.figure_poses(double(f.step + 1) * world_.step_size, f.poses);
	return score;
}

// ---------------------------------------------------------------------------

static std::vector<const double*> positions_of(const World& w) {
	std::vector<const double*> v;
	for (size_t i = 0; i < w.body_count(); i++) v.push_back(w.position(int(i)));
	return v;
}

static std::vector<const double*> rotations_of(const World& w) {
	std::vector<const double*> v;
	for (size_t i = 0; i < w.body_count(); i++) v.push_back(w.rotation(int(i)));
	return v;
}

CharacterEvaluator::CharacterEvaluator(const CharacterProblem& problem)
    : problem_(problem),
      spec_(problem.character()),
      world_(problem.character(), problem.world_settings()),
      tracker_(problem.character().fitness, positions_of(world_), rotations_of(world_), world_.touching_flags()) {
	base_names_ = problem.base_controller_names();
	inputs_.assign(problem.input_names().size(), 0);
	used_.assign(problem.input_names().size(), 0);
	torques_.assign(spec_.angles.size(), 0);
	unstable_torques_.assign(spec_.angles.size(), 0);
	scratch_.assign(spec_.angles.size() + 1, 0);
	mirror_out_.assign(spec_.angles.size() + 1, 0);
	for (size_t k = 0; k < spec_.angles.size(); k++)
		if (!spec_.symmetry.mirrored(int(k))) tree_angle_.push_back(int(k));
	for (int a : tree_angle_) tree_pair_.push_back(spec_.symmetry.pair_of(a));
	// With no servo and no motor every output is a torque, clamped to its range.
	clamp_only_ = true;
	std::vector<int> servos;
	for (size_t k = 0; k < spec_.angles.size(); k++) {
		const AngleSpec& a = spec_.angles[k];
		clamp_only_ &= !a.servo && !a.motor;
		clamp_lo_.push_back(-a.torque), clamp_hi_.push_back(a.torque);
		(a.servo ? servos : a.motor ? motor_angles_ : torque_angles_).push_back(int(k));
	}
	for (size_t k = 0; k < servos.size(); k += 2) {
		ServoLanes l;
		for (int lane = 0; lane < 2; lane++) {
			const size_t i = std::min(k + size_t(lane), servos.size() - 1);
			const AngleSpec& a = spec_.angles[size_t(servos[i])];
			l.angle[lane] = servos[i], l.rate[lane] = int(i);
			l.kp[lane] = a.kp, l.kd[lane] = a.kd, l.lo[lane] = -a.torque, l.hi[lane] = a.torque;
		}
		servo_lanes_.push_back(l);
	}
	world_.plan_rates(servos, rate_plan_);
	rates_.assign(servos.size(), 0);
	terms_.assign(spec_.fitness.term_names.size(), 0);
	term_sum_.assign(spec_.fitness.term_names.size(), 0);
	make_mirror_moves();
	if (spec_.mocap.declared) {
		clip_angles_.assign(spec_.angles.size(), 0);
		tracker_.watch_clip(&spec_.mocap, clip_angles_.data());
	}
}

// The tracked joint angles of the current state, for the fitness's (clip-error).
void CharacterEvaluator::read_clip_angles() {
	for (const MocapTrack& t : spec_.mocap.tracks) clip_angles_[size_t(t.angle)] = world_.angle(t.angle);
}

gp::Score CharacterEvaluator::evaluate(const gp::Individual& ind, const gp::EvalContext& ctx) {
	return run(ind, ctx, nullptr, nullptr);
}

// Reads the sensors the individual's trees use and the angles its servos
// and motors drive (reading a joint angle costs ODE some trigonometry, so
// unused ones are skipped, and none is read twice a step).
void CharacterEvaluator::sense(long step) {
	double* in = inputs_.data();
	const char* used = used_.data();
	// The ball joints' atan2s and the body sensors' are taken together, below.
	world_.angles(angle_plan_, angle_batch_);
	for (const ContactRead& c : contact_reads_) in[c.slot] = world_.touching(c.body) ? 1 : -1;
	const int balance = problem_.balance_slot();
	if (balance_used_) {
		double mean_x = 0, mean_z = 0;
		for (int f : spec_.feet) mean_x += world_.position(f)[0], mean_z += world_.position(f)[2];
		double n = double(spec_.feet.size());
		const double* centre = world_.position(spec_.main_body);
		in[balance] = centre[0] - mean_x / n;
		in[balance + 1] = centre[2] - mean_z / n;
	}
	const int body = problem_.body_slot();
	if (any_body_used_) {
		const int m = spec_.main_body;
		const double* R = world_.rotation(m);
		const double* v = world_.velocity(m);
		const double* w = world_.angular_velocity(m);
		// The body's up (local y) and forward (local z) axes in the world.
		const double up[3] = {R[1], R[5], R[9]}, fwd[3] = {R[2], R[6], R[10]};
		angle_batch_.add(up[2], up[1], in + body + 0, AngleBatch::Plain);   // pitch: leaning toward +z
		angle_batch_.add(up[0], up[1], in + body + 1, AngleBatch::Plain);   // roll: leaning toward +x (left)
		angle_batch_.add(fwd[0], fwd[2], in + body + 2, AngleBatch::Plain); // yaw: turned toward +x
		in[body + 3] = w[0];                       // turning +z over: about +x
		in[body + 4] = -w[2];                      // rolling toward +x: about -z
		in[body + 5] = v[2];
		in[body + 6] = v[0];
		in[body + 7] = world_.position(m)[1];
	}
	angle_batch_.run();
	// The time counter goes up by one at each evaluation of the controllers.
	in[problem_.time_slot()] = double(step + 1);
	in[problem_.clock_slot()] = double(step + 1) * problem_.world_settings().step_size;
	in[problem_.clock_slot() + 1] = 0;
	if (spec_.sense_cycle) {
		double a = 6.283185307179586 * (in[problem_.clock_slot()] / spec_.cycle_period);
		in[problem_.cycle_slot()] = std::sin(a);
		in[problem_.cycle_slot() + 1] = std::cos(a);
	}
	// The clip's angles for the state after this step.
	const int clip = problem_.clip_slot();
	for (size_t k = 0; k < spec_.mocap.tracks.size(); k++)
		if (used[clip + k]) in[clip + k] = spec_.mocap.angle_target(k, step + 1);
}

// The state as the mirrored side sees it (SymmetrySpec): paired joint angles
// and contacts swapped, balance x negated, oscillators shifted; the slots
// each moves, from make_mirror_moves() once per character.
// Only the slots the trees read are made (run() lists them): put(slot,
// value) for each, in one layout or the other below.
template <class Put>
void CharacterEvaluator::mirror_each(Put put) const {
	const SymmetrySpec& sym = spec_.symmetry;
	const double* in = inputs_.data();
	for (int s : mirror_copies_) put(s, in[s]);
	for (const SignedMove& v : mirror_reads_) put(v.to, v.sign * in[v.from]);
	const int clock = problem_.clock_slot();
	put(clock + 1, sym.shift);
	if (spec_.sense_cycle) {
		// The mirrored side's clock runs the symmetry's shift of a period ahead.
		double a = 6.283185307179586 * (in[clock] / spec_.cycle_period + sym.shift);
		const int cycle = problem_.cycle_slot();
		put(cycle, std::sin(a));
		put(cycle + 1, std::cos(a));
	}
}

// The mirrored state in mirrored_, for one-lane runs of the mirrored side.
void CharacterEvaluator::mirror_inputs() {
	double* m = mirrored_.data();
	mirror_each([m](int s, double v) { m[s] = v; });
}

// The mirrored state beside the unmirrored one in pairs_, as two-lane code
// reads it (one instruction loads a pair).
void CharacterEvaluator::pair_inputs() {
	gp::Pair* p = pairs_.data();
	const double* in = inputs_.data();
	mirror_each([p, in](int s, double v) { p[s] = gp::Pair{in[s], v}; });
}

// The slots mirror_inputs moves: each a different slot, read from inputs_.
void CharacterEvaluator::make_mirror_moves() {
	const SymmetrySpec& sym = spec_.symmetry;
	mirrored_.assign(inputs_.size(), 0);
	pairs_.assign(inputs_.size(), gp::Pair{0, 0});
	if (!sym.declared) return;
	for (const SymmetrySpec::AnglePair& p : sym.angles) {
		mirror_moves_.push_back(SignedMove{p.first, p.second, p.sign});
		mirror_moves_.push_back(SignedMove{p.second, p.first, p.sign});
	}
	const int contact = problem_.contact_slot();
	auto slot_of = [&](int body) {
		for (size_t k = 0; k < spec_.contact_bodies.size(); k++)
			if (spec_.contact_bodies[k] == body) return contact + int(k);
		return -1;
	};
	for (const auto& [a, b] : sym.bodies) {
		mirror_moves_.push_back(SignedMove{slot_of(a), slot_of(b), 1});
		mirror_moves_.push_back(SignedMove{slot_of(b), slot_of(a), 1});
	}
	const int balance = problem_.balance_slot(), body = problem_.body_slot();
	mirror_moves_.push_back(SignedMove{balance, balance, -1});
	for (int k = 0; k < body_sensor_count; k++)
		if (body_sensor_mirrored[k]) mirror_moves_.push_back(SignedMove{body + k, body + k, -1});
	// The clip's targets of paired angles swap as the angles do.
	const int clip = problem_.clip_slot();
	for (const SymmetrySpec::AnglePair& p : sym.angles) {
		int a = spec_.mocap.track_of(p.first), b = spec_.mocap.track_of(p.second);
		if (a < 0 || b < 0) continue;
		mirror_moves_.push_back(SignedMove{clip + a, clip + b, p.sign});
		mirror_moves_.push_back(SignedMove{clip + b, clip + a, p.sign});
	}
}

// Every t[a] of n clamped to [lo[a], hi[a]]; false if any was not finite
// (the torques are then not used).  Two at a time in SSE2 registers: maxpd
// of (lo, t) is lo > t ? lo : t and minpd of (hi, t) hi < t ? hi : t,
// which are std::max(t, lo) and std::min(t, hi), the same bits.
static bool clamp_torques(double* t, const double* lo, const double* hi, size_t n) {
	size_t a = 0;
#if defined(__SSE2__)
	const __m128d sign = _mm_set1_pd(-0.0), inf = _mm_set1_pd(HUGE_VAL);
	__m128d finite = _mm_castsi128_pd(_mm_set1_epi32(-1));
	for (; a + 2 <= n; a += 2) {
		const __m128d v = _mm_loadu_pd(t + a);
		finite = _mm_and_pd(finite, _mm_cmplt_pd(_mm_andnot_pd(sign, v), inf));  // |v| < inf: not NaN either
		_mm_storeu_pd(t + a, _mm_min_pd(_mm_loadu_pd(hi + a), _mm_max_pd(_mm_loadu_pd(lo + a), v)));
	}
	bool ok = _mm_movemask_pd(finite) == 3;
#else
	bool ok = true;
#endif
	for (; a < n; a++) {
		ok &= std::isfinite(t[a]);
		t[a] = std::min(std::max(t[a], lo[a]), hi[a]);
	}
	return ok;
}

// Runs one set of controllers into t, each torque clamped to its joint's
// range; false on a non-finite output.
bool CharacterEvaluator::run_set(const std::vector<gp::Program>& trees, double* t) {
	const double* in = inputs_.data();
	size_t n = spec_.angles.size();
	const SymmetrySpec& sym = spec_.symmetry;
	// The mirrored side in the layout its runs read: pairs for two-lane
	// code, mirrored_ for one-lane runs (made once, when one needs it).
	bool mirrored = false;
	if (sym.declared && spec_.layout == Layout::Single) mirror_inputs(), mirrored = true;
	if (sym.declared && spec_.layout != Layout::Single) pair_inputs();
	if (spec_.layout == Layout::Single) {
		// Set nodes add into t; the sum per joint angle is clamped afterwards
		// so that several set nodes cannot add up to superhuman strength.
		std::fill(t, t + n, 0.0);
		if (!std::isfinite(gp::run(trees[0], in, t))) return false;
		if (sym.declared) {
			double* m = mirror_out_.data();
			std::fill(m, m + n, 0.0);
			if (!std::isfinite(gp::run(trees[0], mirrored_.data(), m))) return false;
			for (const SymmetrySpec::AnglePair& p : sym.angles) t[p.second] = p.sign * m[p.first];
		}
	} else {
		// A paired tree runs on both sides at once (gp::run2); each angle is
		// in at most one pair, so the writes are those of one side then the other.
		for (size_t k = 0; k < tree_angle_.size(); k++) {
			const int j = sym.declared ? tree_pair_[k] : -1;
			if (j < 0) {
				// The machine code called here, not through gp::run: a call less a tree.
				const gp::Program& p = trees[k];
				t[tree_angle_[k]] = p.native ? p.native(in) : gp::run(p, in, scratch_.data());
				continue;
			}
			const SymmetrySpec::AnglePair& p = sym.angles[size_t(j)];
			double v[2];
			if (trees[k].native2) {
				const gp::Pair w = trees[k].native2(pairs_.data());
				v[0] = w[0], v[1] = w[1];
			} else {
				if (!mirrored) mirror_inputs(), mirrored = true;
				gp::run2(trees[k], in, mirrored_.data(), scratch_.data(), v);
			}
			t[tree_angle_[k]] = v[0];
			t[p.second] = p.sign * v[1];
		}
	}
	return finish_torques(t);
}

// Whether every t[a] of n is finite, two at a time.
static bool all_finite(const double* t, size_t n) {
	size_t a = 0;
#if defined(__SSE2__)
	const __m128d sign = _mm_set1_pd(-0.0), inf = _mm_set1_pd(HUGE_VAL);
	__m128d finite = _mm_castsi128_pd(_mm_set1_epi32(-1));
	for (; a + 2 <= n; a += 2) finite = _mm_and_pd(finite, _mm_cmplt_pd(_mm_andnot_pd(sign, _mm_loadu_pd(t + a)), inf));
	bool ok = _mm_movemask_pd(finite) == 3;
#else
	bool ok = true;
#endif
	for (; a < n; a++) ok &= std::isfinite(t[a]);
	return ok;
}

// Each output made a torque: a servo's PD control toward its target, a
// motor's speed, each torque clamped; false on a non-finite output (the
// torques are then not used, so the outputs are checked all first).
bool CharacterEvaluator::finish_torques(double* t) {
	const size_t n = spec_.angles.size();
	if (clamp_only_) return clamp_torques(t, clamp_lo_.data(), clamp_hi_.data(), n);
	if (!all_finite(t, n)) return false;
	const double* in = inputs_.data();
	// A servo's output is its target angle: PD control toward it, kp (t -
	// angle) - kd rate, clamped as a torque (clamp_torques' maxpd and minpd).
	world_.rates(rate_plan_, rates_.data());
	const double* rate = rates_.data();
	for (const ServoLanes& l : servo_lanes_) {
		const int a = l.angle[0], b = l.angle[1];
#if defined(__SSE2__)
		auto two = [](const double* x, const double* y) { return _mm_loadh_pd(_mm_load_sd(x), y); };
		const __m128d pd = _mm_sub_pd(_mm_mul_pd(_mm_loadu_pd(l.kp), _mm_sub_pd(two(t + a, t + b), two(in + a, in + b))),
		                              _mm_mul_pd(_mm_loadu_pd(l.kd), two(rate + l.rate[0], rate + l.rate[1])));
		const __m128d v = _mm_min_pd(_mm_loadu_pd(l.hi), _mm_max_pd(_mm_loadu_pd(l.lo), pd));
		_mm_storeh_pd(t + b, v);  // lane 0 last: a lone servo's lanes are the same
		_mm_store_sd(t + a, v);
#else
		for (int lane = 1; lane >= 0; lane--) {
			const int x = l.angle[lane];
			const double v = l.kp[lane] * (t[x] - in[x]) - l.kd[lane] * rate[l.rate[lane]];
			t[x] = std::min(std::max(v, l.lo[lane]), l.hi[lane]);
		}
#endif
	}
	// A motor's output is the speed toward its target; ODE holds it to the torque.
	for (int a : motor_angles_) t[a] = (t[a] - in[a]) / spec_.angles[size_t(a)].motor_time;
	for (int a : torque_angles_) t[a] = std::min(std::max(t[a], clamp_lo_[size_t(a)]), clamp_hi_[size_t(a)]);
	return true;
}

// The torques of this step into torques_.  A blend weighs its two sets by
// the stability measure (thesis 6.8): each set is clamped on its own, then
// mixed; a set with no weight is not run at all.
bool CharacterEvaluator::control() {
	if (direct_) {
		// run_set's calls, without its cases (see run()).
		double* t = torques_.data();
		const double* in = inputs_.data();
		if (!pair_calls_.empty()) {
			pair_inputs();
			const gp::Pair* pairs = pairs_.data();
			for (const PairCall& c : pair_calls_) {
				const gp::Pair v = c.native2(pairs);
				t[c.angle] = v[0];
				t[c.mirror] = c.sign * v[1];
			}
		}
		for (const TreeCall& c : calls_) t[c.angle] = c.native(in);
		return finish_torques(t);
	}
	if (!blending_) return run_set(trees_, torques_.data());
	measure_ = tracker_.signal(spec_.stability.measure);
	weight_ = spec_.stability.weight(measure_);
	double* t = torques_.data();
	double* u = unstable_torques_.data();
	if (weight_ < 1 && !run_set(trees_, t)) return false;
	if (weight_ > 0 && !run_set(unstable_trees_, u)) return false;
	size_t n = spec_.angles.size();
	if (weight_ >= 1) std::copy(u, u + n, t);
	else if (weight_ > 0)
		for (size_t a = 0; a < n; a++) t[a] = (1 - weight_) * t[a] + weight_ * u[a];
	return true;
}

CharacterEvaluator::Outcome CharacterEvaluator::run_test(int test, const std::vector<Push>& pushes, const Start& start,
                                                         double phi, long& steps, Trace* trace,
                                                         const StepObserver* observer) {
	world_.reset(start);
	const bool clip = spec_.mocap.declared;
	if (clip) read_clip_angles();
	tracker_.start(phi);
	const long max_steps = problem_.max_steps();
	for (long s = 0; s < max_steps; s++) {
		sense(s);
		if (!control()) return Outcome::Fail;
		world_.add_torques(torques_.data());
		for (const Push& p : pushes)
			if (p.active(s)) world_.add_force(p.body, p.force);
		world_.step();
		steps = s + 1;
		if (!world_.sane()) return Outcome::Fail;
		if (trace) {
			TraceFrame f;
			f.test = test, f.step = s;
			f.driver = weight_ >= 0.5 ? 1 : 0;
			f.blend = weight_;
			for (size_t b = 0; b < world_.body_count(); b++) f.poses.push_back(world_.pose(int(b)));
			trace->frames.push_back(std::move(f));
		}
		if (observer) (*observer)(StepView{test, s, inputs_.data(), torques_.data(), world_, measure_, weight_});
		if (clip) read_clip_angles();
		Verdict v = tracker_.after_step(steps);
		if (trace) {
			// The terms as they stand: what the test would score if it ended here.
			std::vector<double>& t = trace->frames.back().terms;
			t.resize(terms_.size());
			tracker_.finish(steps, t.data());
		}
		if (v == Verdict::Fail) return Outcome::Fail;
		if (v == Verdict::Exit) return Outcome::Exit;
	}
	return Outcome::Done;
}

// Finds the named trees and compiles them for the step loop: constant
// subtrees folded, which changes no value, only how many nodes run a step;
// defined nodes replaced by their bodies, ADFs by the individual's own (gp-nodes(7)).
// The programs of out (one a name) and the scratch trees are kept from
// individual to individual and compiled into, so set-up allocates nothing
// once they are big enough (an evaluator scores a whole generation).
static bool find_trees(const gp::Individual& ind, const std::vector<std::string>& names, const gp::NodeSet& nodes,
                       std::vector<gp::Program>& out, std::vector<const gp::Tree*>& adfs, gp::Tree& expanded) {
	out.resize(names.size());
	adfs.clear();
	if (nodes.has_definitions())
		for (const gp::Controller& a : ind.adfs) adfs.push_back(&a.tree);
	for (size_t k = 0; k < names.size(); k++) {
		const gp::Controller* c = ind.controller(names[k]);
		if (!c || c->tree.nodes.empty()) return false;
		// A tree with no defined node is compiled where it is, not copied first.
		if (nodes.needs_expanding(c->tree)) {
			expanded = nodes.expand(c->tree, adfs);
			gp::compile(expanded, out[k]);
		} else {
			gp::compile(c->tree, out[k]);
		}
	}
	return true;
}

// Picks the trees that drive the character: a plain record's controllers, or
// a blend's two sets (named by its (blend ...) field, else the sets the
// character's (stability ...) declares).  False when some are missing.
bool CharacterEvaluator::choose_trees(const gp::Individual& ind) {
	std::string sets[2];
	bool blend = blend_sets(ind, spec_, sets);
	blending_ = blend;
	measure_ = weight_ = 0;
	unstable_trees_.clear();
	const std::vector<std::string>& base = base_names_;
	const gp::NodeSet& nodes = problem_.nodes();
	if (!blend) return find_trees(ind, base, nodes, trees_, adfs_, expanded_);
	return find_trees(ind, set_controller_names(sets[0], base), nodes, trees_, adfs_, expanded_) &&
	       find_trees(ind, set_controller_names(sets[1], base), nodes, unstable_trees_, adfs_, expanded_);
}

// flags[i] = 1 for each node of the programs with op `op` and index i < n;
// flags[n] takes the store of every other node.  Without a branch: on random
// trees whether a node is an input goes either way at about every other node,
// and a branch on it made this scan cost 11k cycles an individual (3-4k so).
static void mark_nodes(const std::vector<gp::Program>& set, gp::Op op, char* flags, size_t n) {
	for (const gp::Program& p : set) {
		const gp::Node* const nodes = p.tree.nodes.data();
		const size_t count = p.tree.nodes.size();
		for (size_t k = 0; k < count; k++) {
			// index for a node of op, else n: a product, since the compiler
			// makes a choice (?:) between them a branch again.
			const size_t index = std::min<size_t>(nodes[k].index, n);
			flags[n - (n - index) * size_t(nodes[k].op == op)] = 1;
		}
	}
}

gp::Score CharacterEvaluator::run(const gp::Individual& ind, const gp::EvalContext& ctx, Trace* trace,
                                  const StepObserver* observer) {
	const FitnessSpec& f = spec_.fitness;
	const double phi = ctx.phi();
	gp::Score score;
	score.terms.assign(f.term_names.size(), 0);
	// An individual without the controllers of this character cannot move it.
	if (!choose_trees(ind)) {
		score.failed = true;
		score.fitness = f.failure_score(phi);
		return score;
	}
	// A paired tree runs on both sides at once (run_set): two-lane machine code.
	if (spec_.layout != Layout::Single && spec_.symmetry.declared)
		for (auto* set : {&trees_, &unstable_trees_})
			for (size_t k = 0; k < set->size() && k < tree_pair_.size(); k++) (*set)[k].paired = tree_pair_[k] >= 0;
	jit_.compile({&trees_, &unstable_trees_});
	// One set of trees of one angle each, all machine code (a paired tree's
	// two-lane code): control() calls them itself.
	calls_.clear(), pair_calls_.clear();
	direct_ = !blending_ && spec_.layout != Layout::Single;
	for (size_t k = 0; k < trees_.size() && direct_; k++) {
		const int j = spec_.symmetry.declared ? tree_pair_[k] : -1;
		if (j < 0) {
			direct_ = trees_[k].native != nullptr;
			calls_.push_back(TreeCall{trees_[k].native, tree_angle_[k]});
			continue;
		}
		const SymmetrySpec::AnglePair& p = spec_.symmetry.angles[size_t(j)];
		direct_ = trees_[k].native2 != nullptr;
		pair_calls_.push_back(PairCall{trees_[k].native2, tree_angle_[k], p.second, p.sign});
	}
	const size_t slots = used_.size();
	marks_.assign(slots + 1, 0);
	for (const auto* set : {&trees_, &unstable_trees_}) mark_nodes(*set, gp::Op::Input, marks_.data(), slots);
	// A watcher sees every sensor.
	for (size_t s = 0; s < slots; s++) used_[s] = char(marks_[s] | (observer != nullptr));
	// The mirrored side of a symmetric character reads the same slots of the
	// mirrored inputs, some of them moved there from other slots: those are
	// read too (not the slots no tree reads on either side, such as the body
	// sensors of a character without Body nodes).
	if (spec_.symmetry.declared) {
		tree_read_.assign(used_.begin(), used_.end());
		for (const SignedMove& v : mirror_moves_)
			if (tree_read_[size_t(v.to)]) used_[size_t(v.from)] = 1;
		// What mirror_inputs makes: each slot a tree reads (an oscillator
		// its clock; the phase offset and the cycle it sets itself), moved
		// there or copied.
		std::fill(marks_.begin(), marks_.end(), 0);
		for (const auto* set : {&trees_, &unstable_trees_}) mark_nodes(*set, gp::Op::Osc, marks_.data(), slots);
		for (size_t s = 0; s < slots; s++) tree_read_[s] |= marks_[s];
		mirror_reads_.clear(), mirror_copies_.clear();
		std::vector<char>& moved = moved_;
		moved.assign(tree_read_.size(), 0);
		for (const SignedMove& v : mirror_moves_) {
			moved[size_t(v.to)] = 1;
			if (tree_read_[size_t(v.to)]) mirror_reads_.push_back(v);
		}
		for (size_t s = 0; s < tree_read_.size(); s++)
			if (tree_read_[s] && !moved[s]) mirror_copies_.push_back(int(s));
	}
	// A servo or motor needs its angle every step: read once, in sense().
	for (size_t a = 0; a < spec_.angles.size(); a++)
		if (spec_.angles[a].servo || spec_.angles[a].motor) used_[a] = 1;
	any_body_used_ = false;
	for (int k = 0; k < body_sensor_count; k++) any_body_used_ |= used_[size_t(problem_.body_slot() + k)] != 0;
	// What sense() reads each step, from these flags once.
	world_.plan_angles(used_.data(), inputs_.data(), angle_plan_);
	contact_reads_.clear();
	for (size_t k = 0; k < spec_.contact_bodies.size(); k++)
		if (used_[size_t(problem_.contact_slot()) + k]) contact_reads_.push_back(ContactRead{problem_.contact_slot() + int(k), spec_.contact_bodies[k]});
	balance_used_ = (used_[size_t(problem_.balance_slot())] || used_[size_t(problem_.balance_slot() + 1)]) && !spec_.feet.empty();
	std::unique_lock<std::mutex> turn(quick_step_turn, std::defer_lock);
	if (problem_.world_settings().quick) turn.lock();

	std::fill(term_sum_.begin(), term_sum_.end(), 0.0);
	double fitness_sum = 0;
	int tests = 0;
	for (size_t k = 0; k < f.tests.size() && !score.failed; k++) {
		std::string purpose = "test-" + std::to_string(k);
		gp::Rng rng(ctx.seed, ctx.generation, ind.id, purpose);
		std::vector<Push> pushes = f.tests[k].draw(rng);
		Start start = f.tests[k].draw_start(rng);
		if (problem_.world_settings().quick) dRandSetSeed((unsigned long)(gp::Rng(ctx.seed, ctx.generation, ind.id, "ode-" + purpose).next()));
		long steps = 0;
		Outcome o = run_test(int(k), pushes, start, phi, steps, trace, observer);
		score.steps += steps;
		tracker_.finish(steps, terms_.data());
		double penalty = 0;
		for (size_t i = 1; i < terms_.size(); i++) penalty += terms_[i];
		double fitness = terms_[0] - phi * penalty;
		if (o == Outcome::Fail || !std::isfinite(fitness)) score.failed = true;
		for (size_t i = 0; i < terms_.size(); i++) term_sum_[i] += std::isfinite(terms_[i]) ? terms_[i] : 0;
		fitness_sum += fitness;
		tests++;
	}
	for (size_t i = 0; i < terms_.size(); i++) score.terms[i] = term_sum_[i] / tests;
	score.fitness = score.failed ? f.failure_score(phi) : fitness_sum / tests;
	return score;
}

// ---------------------------------------------------------------------------

std::unique_ptr<gp::Problem> load_character(const gp::Sexp& root, const std::string& path, const gp::Config& cfg) {
	init_ode_for_thread();
	std::vector<std::string> known = gp::Config::known_keys();
	ConfigLookup lookup = [&cfg, &known](const std::string& key, double& value) {
		if (std::find(known.begin(), known.end(), key) == known.end()) return false;
		value = cfg.number(key);
		return true;
	};
	CharacterSpec spec = parse_character(root, path, lookup);
	long max_steps = cfg.has("maxSteps") ? cfg.integer("maxSteps") : spec.fitness.max_steps;
	auto problem = std::make_unique<CharacterProblem>(std::move(spec), WorldSettings::from_config(cfg), max_steps);
	gp::NodeSet& nodes = problem->nodes();
	for (const auto& [name, on] : cfg.node_switches()) nodes.enable(name, on);  // a switch for no node here is ignored
	if (cfg.has("constMean")) nodes.const_mean = cfg.number("constMean");
	if (cfg.has("constDeviation")) nodes.const_dev = cfg.number("constDeviation");
	return problem;
}

}  // namespace sim
