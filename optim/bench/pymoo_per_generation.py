"""pymoo's NSGA2 time per generation, excluding evaluation, on the setup of optim's
`benches/nsga2.rs`: pop 200, 4 variables, 2 objectives (ZDT1 with n_var=4), pymoo's defaults
(SBX eta 15 prob 0.9, PM eta 20, binary tournament, rank-and-crowding survival, duplicate
elimination).

    python3 -m venv /tmp/pymoo-venv && /tmp/pymoo-venv/bin/pip install -r optim/bench/requirements.txt
    /tmp/pymoo-venv/bin/python optim/bench/pymoo_per_generation.py [--gens 300] [--repeats 3]

Per generation: time of algorithm.ask() (mating) plus algorithm.tell() (survival), with the
evaluation between them (evaluator.eval) not timed. Same warm-up as the Rust benchmark (initial
population plus 20 generations). Prints the median.
"""
import argparse
import statistics
import time

import numpy as np
import pymoo
from pymoo.algorithms.moo.nsga2 import NSGA2
from pymoo.problems import get_problem
from pymoo.termination import get_termination


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--gens", type=int, default=300)
    ap.add_argument("--repeats", type=int, default=3)
    a = ap.parse_args()
    problem = get_problem("zdt1", n_var=4)
    times = []
    for rep in range(a.repeats):
        algorithm = NSGA2(pop_size=200)
        algorithm.setup(problem, termination=get_termination("n_gen", 10**9), seed=rep + 1, verbose=False)
        for g in range(21 + a.gens):
            t0 = time.perf_counter()
            pop = algorithm.ask()
            t1 = time.perf_counter()
            algorithm.evaluator.eval(problem, pop)
            t2 = time.perf_counter()
            algorithm.tell(infills=pop)
            t3 = time.perf_counter()
            if g >= 21:
                times.append((t1 - t0) + (t3 - t2))
    med = statistics.median(times)
    print(f"pymoo {pymoo.__version__}, numpy {np.__version__}: {len(times)} generations, "
          f"median {med * 1e3:.3f} ms per generation excluding evaluation "
          f"(p10 {np.percentile(times, 10) * 1e3:.3f} ms, p90 {np.percentile(times, 90) * 1e3:.3f} ms)")


if __name__ == "__main__":
    main()
