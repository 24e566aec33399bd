"""The GIL is released while a run goes on: two threads run two simulations at once."""

import threading
import time

import numpy as np

import ofnsim

CASE = "scenes/benchmark/run_case3.yaml"
# 8 s of flight: each run still takes seconds (the checks below need > 0.5 s), and two of them
# overlap; 20 s made this the suite's second-longest test.
SETS = ["run.duration=8 s", "run.record_wall_time=false"]


def test_python_runs_while_a_simulation_runs():
    span = {}

    def work():
        span["start"] = time.perf_counter()
        span["run"] = ofnsim.run(CASE, SETS)
        span["end"] = time.perf_counter()

    t = threading.Thread(target=work)
    ticks = []
    t.start()
    while t.is_alive():
        ticks.append(time.perf_counter())
        time.sleep(0.001)
    t.join()
    start, end = span["start"], span["end"]
    # The main thread ran all along the run, not only before and after it: with the GIL held
    # by the run it could not take a single step in the middle of it.
    middle = [x for x in ticks if start + 0.2 * (end - start) < x < end - 0.2 * (end - start)]
    assert end - start > 0.5, "the run is too short to tell"
    assert len(middle) > 10
    assert span["run"].status in ("arrived", "timeout")


def test_two_threads_run_two_simulations_as_one_thread_does():
    alone = [ofnsim.run(CASE, SETS, seed=s) for s in (1, 2)]
    out = {}
    spans = {}

    def work(seed):
        t0 = time.perf_counter()
        out[seed] = ofnsim.run(CASE, SETS, seed=seed)
        spans[seed] = (t0, time.perf_counter())

    threads = [threading.Thread(target=work, args=(s,)) for s in (1, 2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    # They overlapped in time, and each is the run it is alone (deterministic, no shared state).
    (a0, a1), (b0, b1) = spans[1], spans[2]
    assert a0 < b1 and b0 < a1
    for s, r in zip((1, 2), alone):
        assert out[s].summary == r.summary
        for c in r.columns:
            np.testing.assert_array_equal(out[s][c], r[c], err_msg=c)
