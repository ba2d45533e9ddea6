"""Long calls release the GIL: two threads plan at the same time (their calls overlap in
time, which cannot happen while one of them holds the GIL) and get the results one
thread gets; a pure-Python thread keeps running while another plans."""
import threading
import time

import numpy as np
import pytest

import chargenav as cn

# A long query on random512-10-0 (the benchmark's map): about 10^5 expansions.
START, GOAL = (5, 5), (500, 500)


def test_two_threads_plan_at_once(random512):
    planners = [cn.Planner(random512, "traditional", heuristic="octile", corner_rule="need_both") for _ in range(2)]
    ref = planners[0].plan(START, GOAL, cells=True)
    barrier = threading.Barrier(2)
    spans, results, errors = [None, None], [None, None], []

    def work(i):
        try:
            barrier.wait()
            t0 = time.perf_counter()
            for _ in range(3):
                results[i] = planners[i].plan(START, GOAL, cells=True, metrics=False)
            spans[i] = (t0, time.perf_counter())
        except Exception as e:  # pragma: no cover - reported below
            errors.append(e)

    threads = [threading.Thread(target=work, args=(i,)) for i in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert not errors, errors
    for r in results:
        assert np.array_equal(r.path, ref.path) and r.expanded == ref.expanded
    # NB: with the GIL held through the search, the second thread could not even take
    # its first timestamp before the first thread's three calls had returned.
    (a0, a1), (b0, b1) = spans
    assert a0 < b1 and b0 < a1, f"the calls did not overlap: {spans}"


def test_python_runs_while_a_thread_plans(random512):
    p = cn.Planner(random512, "improved")
    count = 0
    done = threading.Event()

    def spin():
        nonlocal count
        while not done.is_set():
            count += 1

    t = threading.Thread(target=spin)
    t.start()
    try:
        # NB: the spinning thread holds the GIL between switches; a planning call that
        # released nothing would block it for the whole call. Count only during calls.
        during = 0
        for _ in range(3):
            c0 = count
            p.plan(START, GOAL, cells=True, metrics=False)
            during += count - c0
    finally:
        done.set()
        t.join()
    assert during > 0


def test_same_planner_from_two_threads_is_refused_not_raced(random512):
    p = cn.Planner(random512, "traditional")
    barrier = threading.Barrier(2)
    outcomes = []

    def work():
        barrier.wait()
        try:
            for _ in range(5):
                p.plan(START, GOAL, cells=True, metrics=False)
            outcomes.append("ok")
        except RuntimeError as e:
            assert "not thread-safe" in str(e)
            outcomes.append("refused")

    threads = [threading.Thread(target=work) for _ in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    # Either the calls happened not to overlap (both ok) or one was refused; never a crash
    # or a wrong result.
    assert sorted(outcomes) in (["ok", "ok"], ["ok", "refused"], ["refused", "refused"])
    assert np.array_equal(p.plan(START, GOAL, cells=True).path, cn.Planner(random512, "traditional").plan(
        START, GOAL, cells=True).path)
