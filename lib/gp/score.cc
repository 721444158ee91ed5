#include "gp/score.hpp"

#include <atomic>
#include <cmath>
#include <exception>
#include <mutex>
#include <thread>


namespace gp {

void apply_score(Individual& ind, const Score& s, const std::vector<std::string>& term_names) {
	ind.scored = true;
	bool finite = std::isfinite(s.fitness) && !std::isnan(s.fitness);
	ind.fitness = finite ? s.fitness : kFailedFitness;
	ind.steps = s.steps;
	ind.failed = s.failed || !finite;
	ind.terms.clear();
	for (size_t i = 0; i < term_names.size(); i++)
		ind.terms.emplace_back(term_names[i], i < s.terms.size() ? s.terms[i] : 0.0);
}

void score_population(std::vector<Individual>& pop, const Problem& p, const EvalContext& base, bool use_record_gen,
                      int jobs, const std::function<void(size_t)>& progress) {
	std::vector<std::string> names = p.term_names();
	std::atomic<size_t> next{0}, done{0};
	std::exception_ptr failure;
	std::mutex failure_lock;
	auto work = [&]() {
		try {
			std::unique_ptr<Evaluator> ev = p.make_evaluator();
			for (size_t i; (i = next++) < pop.size();) {
				EvalContext ctx = base;
				if (use_record_gen) ctx.generation = pop[i].gen;
				apply_score(pop[i], ev->evaluate(pop[i], ctx), names);
				done++;
			}
		} catch (...) {
			std::lock_guard<std::mutex> g(failure_lock);
			if (!failure) failure = std::current_exception();
			next = pop.size();
		}
	};
	jobs = std::max(1, std::min<int>(jobs, int(pop.size())));
	std::vector<std::thread> threads;
	for (int j = 1; j < jobs; j++) threads.emplace_back(work);
	if (progress) {
		// The calling thread reports while the others work.
		std::thread reporter([&] {
			while (done < pop.size() && !failure) {
				progress(done);
				std::this_thread::sleep_for(std::chrono::milliseconds(200));
			}
		});
		work();
		for (auto& t : threads) t.join();
		reporter.join();
		progress(done);
	} else {
		work();
		for (auto& t : threads) t.join();
	}
	if (failure) std::rethrow_exception(failure);
}

}  // namespace gp
