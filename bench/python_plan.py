#!/usr/bin/env python3
"""The Python `Planner.plan` call against the library's `Planner::plan` (docs/performance.md,
"Python").

    PYTHONPATH=build/python /usr/bin/python3 bench/python_plan.py [--rounds 15] [--problems 10]

On MovingAI random512-10-0 (data/third_party/movingai), the longest `--problems` problems of
its .scen file, for the traditional planner (its defaults, SPEC Eq. 1-2, and the MovingAI
rule) and the improved planner (fields computed once per Planner): each round times, per problem, one Python call (time.perf_counter around
`Planner.plan(start, goal, cells=True, metrics=False)`: argument conversion, the GIL
released, the search, the (N, 2) path arrays) and one C++ call (steady_clock around
Planner::plan inside the extension, `Planner._time_cpp_plan`), in alternating order, so
both see the same machine load; --clock cpu (default) measures the thread's CPU time on both
sides (time.thread_time, CLOCK_THREAD_CPUTIME_ID), --clock wall the wall clock. Reports the medians over rounds of the summed times and
their ratio, and the fixed per-call overhead on a 10x10 map where the search is ~1 us.
"""
import argparse
import pathlib
import statistics
import sys
import time

import numpy as np

import chargenav as cn

ROOT = pathlib.Path(__file__).resolve().parents[1]


def scen_problems(path, height, count):
    rows = [l.split("\t") for l in pathlib.Path(path).read_text().splitlines()[1:] if l.strip()]
    rows.sort(key=lambda r: float(r[8]))
    # NB: .scen rows are top-down; the loader flips rows (row 0 at the bottom).
    return [((int(r[4]), height - 1 - int(r[5])), (int(r[6]), height - 1 - int(r[7]))) for r in rows[-count:]]


def bench(planner, problems, rounds, cpu):
    clock = time.thread_time if cpu else time.perf_counter
    py_tot, cpp_tot = [], []
    for k in range(rounds):
        py_sum = cpp_sum = 0.0
        for s, g in problems:
            def py_call():
                t0 = clock()
                planner.plan(s, g, cells=True, metrics=False)
                return clock() - t0

            def cpp_call():
                return planner._time_cpp_plan(s, g, 1, cpu)[0]

            if k % 2 == 0:
                py_sum += py_call()
                cpp_sum += cpp_call()
            else:
                cpp_sum += cpp_call()
                py_sum += py_call()
        py_tot.append(py_sum)
        cpp_tot.append(cpp_sum)
    return statistics.median(py_tot), statistics.median(cpp_tot), py_tot, cpp_tot


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--data", default=str(ROOT / "data" / "third_party" / "movingai"))
    ap.add_argument("--rounds", type=int, default=15)
    ap.add_argument("--problems", type=int, default=10)
    ap.add_argument("--clock", choices=["wall", "cpu"], default="cpu",
                    help="cpu (default): the thread's CPU time on both sides, which preemption on a loaded "
                         "machine does not inflate; wall: perf_counter / steady_clock")
    a = ap.parse_args()
    m = cn.load_map(f"{a.data}/random512-10-0.map")
    problems = scen_problems(f"{a.data}/random512-10-0.map.scen", m.height, a.problems)
    print(f"{m}; {len(problems)} longest .scen problems, {a.rounds} rounds (alternating order), {a.clock} clock")
    configs = [("traditional", {}), ("traditional", dict(heuristic="octile", corner_rule="need_both")),
               ("improved", {})]
    for name, opts in configs:
        p = cn.Planner(m, name, **opts)
        label = name + (" (MovingAI rule: octile, need_both)" if opts else "")
        r = p.plan(*problems[-1], cells=True)
        for s, g in problems:  # warm-up: the workspace grows to the map once
            p.plan(s, g, cells=True, metrics=False)
        py, cpp, pys, cpps = bench(p, problems, a.rounds, a.clock == "cpu")
        print(f"{label}:\n  python {py * 1e3:8.2f} ms  C++ {cpp * 1e3:8.2f} ms  ratio {py / cpp:.4f}  "
              f"(per round ratio min {min(x / y for x, y in zip(pys, cpps)):.4f} max "
              f"{max(x / y for x, y in zip(pys, cpps)):.4f}; longest problem {r.expanded} expanded, "
              f"{len(r.path)} points)")
    tiny = cn.load_map(str(ROOT / "data" / "maps" / "paper_10x10.txt"))
    p = cn.Planner(tiny, "traditional")
    s, g = tiny.start, tiny.goal
    n = 20000
    cpp = statistics.median(p._time_cpp_plan(s, g, n))
    t0 = time.perf_counter()
    for _ in range(n):
        p.plan(s, g, cells=True, metrics=False)
    py = (time.perf_counter() - t0) / n
    print(f"per-call overhead on paper_10x10: python {py * 1e6:.2f} us per call, C++ median {cpp * 1e6:.2f} us: "
          f"{(py - cpp) * 1e6:.2f} us of conversion, GIL release and result arrays")
    d = cn.distance_field(m)
    v = d.values
    print(f"fields without a copy: values data {v.__array_interface__['data'][0]:#x} = library buffer "
          f"{d.data_address:#x} + {(m.width + 3) * 8} bytes: {v.__array_interface__['data'][0] == d.data_address + (m.width + 3) * 8}; "
          f"base is the field: {v.base is d}; owndata {v.flags.owndata}; shares memory with a second access: "
          f"{np.shares_memory(v, d.values)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
