"""ofnsim.Simulation: stepping a run tick by tick is the run."""

import numpy as np
import pytest

import ofnsim
from conftest import assert_same_tree, cli

CASE1 = "scenes/benchmark/case1.yaml"


@pytest.mark.parametrize("chunks", [[7], [1, 1, 3, 1000, 13]])
def test_stepping_to_the_end_is_the_full_run(tmp_path, chunks):
    sets = ["run.record_wall_time=false", "guidance.cruise_speed=8 ft/s"]
    p = cli("run", CASE1, "--set", sets[0], "--set", sets[1], "--out", tmp_path / "cli", "-q")
    assert p.returncode == 0, p.stderr
    sim = ofnsim.Simulation(CASE1, sets, out=tmp_path / "py")
    sim.reset()
    i, ticks = 0, 0
    while True:
        n = chunks[min(i, len(chunks) - 1)]
        before = sim.tick
        going = sim.step(n)
        if going:
            assert sim.tick == before + n
        ticks += n
        i += 1
        if not going:
            break
    assert sim.done()
    r = sim.finish()
    assert_same_tree(tmp_path / "cli", tmp_path / "py")
    assert r.status == "arrived"


def test_state_between_ticks(tmp_path):
    sim = ofnsim.Simulation(CASE1, {"run.record_wall_time": False})
    s0 = sim.reset()
    assert sim.tick == 0 and s0["t_s"] == 0.0
    start = np.array(sim._live().state()["p_W"])
    r_full = ofnsim.run(CASE1, {"run.record_wall_time": False})
    np.testing.assert_array_equal(start, [r_full["x_m"][0], r_full["y_m"][0], r_full["z_m"][0]])
    assert sim.step(100)
    # After 100 ticks of 0.01 s: the state at t = 1 s is the log row of t = 1 s.
    s = sim.state()
    assert s["t_s"] == pytest.approx(1.0)
    row = int(np.argmin(np.abs(r_full["t_s"] - 1.0)))
    np.testing.assert_array_equal(s["p_W"], [r_full["x_m"][row], r_full["y_m"][row],
                                             r_full["z_m"][row]])
    assert sim.command()["valid"]
    assert set(sim.nav()) >= {"p_W", "v_W", "q_WB"}
    # A run finished early is interrupted at its tick, with its files.
    r = sim.finish()
    assert r.status == "interrupted" and r.summary["ticks"] == 100


def test_reset_starts_again_deterministically():
    sim = ofnsim.Simulation(CASE1, {"run.record_wall_time": False,
                                    "sensors.nav.position_noise_sigma": 0.3})
    runs = []
    for seed in (5, 5, 6):
        sim.reset(seed)
        while sim.step(50):
            pass
        runs.append(sim.finish())
    np.testing.assert_array_equal(runs[0]["x_m"], runs[1]["x_m"])
    assert runs[0].summary == runs[1].summary
    assert runs[2].summary["seed"] == 6


def test_lidar_points_of_the_last_step():
    sim = ofnsim.Simulation("scenes/benchmark/run_case3.yaml", ["run.duration=3 s"])
    sim.reset()
    seen = 0
    while sim.step(10):
        pts = sim.lidar()
        assert pts.dtype == ofnsim.LIDAR_POINT_DTYPE
        if len(pts):
            assert (pts["t_s"] <= sim.t_s + 1e-9).all()
            seen += int((pts["hit"] == 1).sum())
    r = sim.finish()
    # Every point delivered is one row of lidar_hits.csv.
    assert seen > 0 and seen == len(r.lidar["range_m"])


def test_step_needs_reset_and_a_positive_count():
    sim = ofnsim.Simulation(CASE1)
    with pytest.raises(RuntimeError):
        sim.step(1)
    sim.reset()
    with pytest.raises(ValueError):
        sim.step(0)
