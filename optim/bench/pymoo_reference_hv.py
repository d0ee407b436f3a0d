"""Reference hypervolumes for optim's tests: pymoo's NSGA2 (its defaults: SBX eta 15 prob 0.9,
PM eta 20, binary tournament, duplicate elimination) on the standard problems.

    python3 -m venv /tmp/pymoo-venv && /tmp/pymoo-venv/bin/pip install -r optim/bench/requirements.txt
    /tmp/pymoo-venv/bin/python optim/bench/pymoo_reference_hv.py [--seeds 10]

Prints, per problem: the reference point, HV of the final feasible front (mean, std, min, max over
seeds) and the HV of the true front (pymoo's analytic front where it has one, else a dense sample).
The reference points are the ones in optim::problems::reference_point.
"""
import argparse
import numpy as np
import pymoo
from pymoo.algorithms.moo.nsga2 import NSGA2
from pymoo.indicators.hv import HV
from pymoo.optimize import minimize
from pymoo.problems import get_problem

REF = {
    "zdt1": [1.1, 1.1],
    "zdt2": [1.1, 1.1],
    "zdt3": [1.1, 1.1],
    "dtlz2": [1.1, 1.1],
    "bnh": [140.0, 50.0],
    "tnk": [1.2, 1.2],
    "srn": [250.0, 0.0],
    "osy": [0.0, 80.0],
}


def true_front(name, problem):
    if name == "tnk":
        # the front lies on g1 = 0: r^2 = 1 + 0.1 cos(16 theta), theta = atan(x1/x2), keep g2 <= 0
        th = np.linspace(0.0, np.pi / 2, 200001)
        r = np.sqrt(1.0 + 0.1 * np.cos(16.0 * th))
        x1, x2 = r * np.sin(th), r * np.cos(th)
        ok = (x1 - 0.5) ** 2 + (x2 - 0.5) ** 2 <= 0.5
        return np.column_stack([x1[ok], x2[ok]])
    if name in ("osy",):
        return None
    kw = {"n_pareto_points": 10000} if name.startswith("zdt") else {}
    try:
        return problem.pareto_front(**kw)
    except Exception:
        return problem.pareto_front()


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--seeds", type=int, default=10)
    ap.add_argument("--pop", type=int, default=100)
    ap.add_argument("--gen", type=int, default=250)
    ap.add_argument("--problems", default=",".join(REF))
    a = ap.parse_args()
    print(f"pymoo {pymoo.__version__}, numpy {np.__version__}, pop {a.pop}, n_gen {a.gen}, seeds 1..{a.seeds}")
    for name in a.problems.split(","):
        kw = {"n_obj": 2, "n_var": 11} if name == "dtlz2" else {}
        problem = get_problem(name, **kw)
        ind = HV(ref_point=np.array(REF[name]))
        hvs = []
        for seed in range(1, a.seeds + 1):
            res = minimize(problem, NSGA2(pop_size=a.pop), ("n_gen", a.gen), seed=seed, verbose=False)
            hvs.append(ind(res.F) if res.F is not None else 0.0)
        hvs = np.array(hvs)
        pf = true_front(name, problem)
        pf_hv = ind(pf) if pf is not None else float("nan")
        print(f"{name:6s} ref {REF[name]}  HV mean {hvs.mean():.6f} std {hvs.std():.6f} "
              f"min {hvs.min():.6f} max {hvs.max():.6f}  true-front HV {pf_hv:.6f}")


if __name__ == "__main__":
    main()
