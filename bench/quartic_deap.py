#!/usr/bin/python3
"""The quartic with DEAP, with the settings of the toolkit's quartic bench:
population 500, 50 generations, tournament 7, crossover 0.8, mutation 0.1,
at most 100 nodes, Koza's sets: + - * / and x.  Prints one
line per seed: "deap SEED solved|unsolved SECONDS best error E", SECONDS the CPU time
of the run (time.process_time), so a loaded machine does not count."""
import math
import operator
import random
import sys
import time

from deap import algorithms, base, creator, gp, tools


def protected_div(a, b):
    return 1.0 if abs(b) < 1e-6 else a / b


POINTS = [-1 + 0.1 * i for i in range(20)]


def error(individual, toolbox):
    f = toolbox.compile(expr=individual)
    total = 0.0
    for x in POINTS:
        try:
            total += abs(f(x) - (x**4 + x**3 + x**2 + x))
        except OverflowError:
            return (math.inf,)
    return (total if math.isfinite(total) else math.inf,)


def run(seed):
    random.seed(seed)
    pset = gp.PrimitiveSet("MAIN", 1)
    for op in (operator.add, operator.sub, operator.mul, protected_div):
        pset.addPrimitive(op, 2)
    pset.renameArguments(ARG0="x")
    if not hasattr(creator, "FitnessMin"):
        creator.create("FitnessMin", base.Fitness, weights=(-1.0,))
        creator.create("Individual", gp.PrimitiveTree, fitness=creator.FitnessMin)
    tb = base.Toolbox()
    tb.register("expr", gp.genHalfAndHalf, pset=pset, min_=1, max_=5)
    tb.register("individual", tools.initIterate, creator.Individual, tb.expr)
    tb.register("population", tools.initRepeat, list, tb.individual)
    tb.register("compile", gp.compile, pset=pset)
    tb.register("evaluate", error, toolbox=tb)
    tb.register("select", tools.selTournament, tournsize=7)
    tb.register("mate", gp.cxOnePoint)
    tb.register("expr_mut", gp.genFull, min_=0, max_=2)
    tb.register("mutate", gp.mutUniform, expr=tb.expr_mut, pset=pset)
    limit = gp.staticLimit(key=len, max_value=100)
    tb.decorate("mate", limit)
    tb.decorate("mutate", limit)
    start = time.process_time()
    pop = tb.population(n=500)
    hof = tools.HallOfFame(1)
    algorithms.eaSimple(pop, tb, 0.8, 0.1, 49, halloffame=hof, verbose=False)
    best = hof[0].fitness.values[0]
    print("deap\t%d\t%s\t%.4f s\tbest error %.3g" % (seed, "solved" if best <= 0.2 else "unsolved",
                                                     time.process_time() - start, best))


for s in sys.argv[1:] or ["1"]:
    run(int(s))
