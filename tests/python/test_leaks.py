"""No leak over 10^4 calls: reference counts of the objects passed in stay the same,
Python's own allocations (tracemalloc) and the process's resident memory stay bounded.
Each bound is far below what one leaked result per call would add (a PlanResult of the
paper map holds ~1 kB: 10^4 of them are ~10 MB)."""
import gc
import sys
import tracemalloc

import numpy as np

import chargenav as cn

N = 10_000


def rss_kib():
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * 4  # pages of 4 KiB


def test_no_leak_over_many_plan_calls(paper20):
    p = cn.Planner(paper20, "improved")
    for _ in range(500):  # warm-up: allocator pools, caches
        p.plan().path.sum()
    gc.collect()
    refs = (sys.getrefcount(paper20), sys.getrefcount(p))
    rss0 = rss_kib()
    tracemalloc.start()
    snap0 = tracemalloc.take_snapshot()
    for _ in range(N):
        r = p.plan()
        r.path.sum()
        r.grid_path.shape
        r.metrics["length_m"]
    del r
    gc.collect()
    snap1 = tracemalloc.take_snapshot()
    tracemalloc.stop()
    grown = sum(s.size_diff for s in snap1.compare_to(snap0, "filename"))
    assert (sys.getrefcount(paper20), sys.getrefcount(p)) == refs
    assert grown < 200_000, f"Python allocations grew by {grown} bytes over {N} calls"
    assert rss_kib() - rss0 < 4096, f"RSS grew by {rss_kib() - rss0} KiB over {N} calls"


def test_no_leak_over_many_field_views_and_errors(paper20):
    d = cn.distance_field(paper20)
    m = cn.GridMap.from_numpy(np.zeros((4, 4), bool))
    for _ in range(200):
        d.values.sum()
    gc.collect()
    refs = (sys.getrefcount(d), sys.getrefcount(m))
    rss0 = rss_kib()
    for i in range(N):
        d.values[1, 1]
        d.padded.shape
        try:
            cn.plan(m, (9, 9), (0, 0))
        except ValueError:
            pass
    gc.collect()
    assert (sys.getrefcount(d), sys.getrefcount(m)) == refs
    assert rss_kib() - rss0 < 4096
