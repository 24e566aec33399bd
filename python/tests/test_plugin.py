"""A guidance plug-in written in Python flies through the C plug-in interface, in the package
(the process's interpreter) and in the ofnsim program (its embedding library), with the checks
of any plug-in."""

import textwrap

import pytest

import ofnsim
from conftest import PLANNER, assert_same_tree, cli

CASE1 = "scenes/benchmark/case1.yaml"
FAST = ["run.record_wall_time=false"]


def test_the_example_planner_flies_case3_over_the_wall(tmp_path):
    # run_case3.yaml: case 3's scene with the benchmark's LIDAR and limits (case3.yaml alone
    # has no LIDAR: a reactive planner would fly blind into the wall).
    scene = "run_case3.yaml"
    sets = FAST + ['guidance={plugin: "%s"}' % PLANNER]
    r = ofnsim.run("scenes/benchmark/" + scene, sets, out=tmp_path / "py")
    # Arrived without touching the wall (3 ft thick, 66 ft tall across the whole course), so it
    # went over: the climb the planner derives from the LIDAR hits ahead.
    assert r.status == "arrived" and r.summary["collisions"] == 0
    assert r["z_m"].max() > 66 * 0.3048
    assert r.summary["guidance"]["planner"] == "potential_field"
    assert "guidance_z_target_m" in r.columns
    # The program flies the same class through libofnsim_pyguidance.so: the same files.
    p = cli("run", "scenes/benchmark/" + scene, *sum((["--set", s] for s in sets), []),
            "--out", tmp_path / "cli", "-q")
    assert p.returncode == 0, p.stderr
    assert_same_tree(tmp_path / "cli", tmp_path / "py")


def write_plugin(tmp_path, body):
    f = tmp_path / "plug.py"
    f.write_text(textwrap.dedent(body))
    return f"python:{f}:P"


HOVER = """
    import math
    class P:
        def __init__(self, config):
            self.start = config["mission"]["start"]
        def step(self, inputs):
            self.t = inputs.t_s
            {step}
        def sample(self, t):
            {sample}
            return (self.start, [0, 0, 0], [0, 0, 0], 0.0, 0.0)
"""


@pytest.mark.parametrize("program", [False, True])
def test_a_non_finite_command_ends_the_run_with_status_error(tmp_path, program):
    target = write_plugin(tmp_path, HOVER.format(
        step="pass", sample="if t > 2: return ([math.nan, 0, 0], [0, 0, 0], [0, 0, 0], 0, 0)"))
    sets = FAST + ['guidance={plugin: "%s"}' % target]
    if program:
        assert cli("run", CASE1, "--set", sets[0], "--set", sets[1], "--out",
                   tmp_path / "o", "-q").returncode == 0
        r = ofnsim.load(tmp_path / "o")
    else:
        r = ofnsim.run(CASE1, sets)
    assert r.status == "error"
    assert r.summary["error"]["module"] == "guidance"
    assert "non-finite command" in r.summary["error"]["message"]
    assert r.summary["error"]["t_s"] == pytest.approx(2.01)


def test_exceptions_in_the_plugin_end_the_run_and_say_why(tmp_path):
    target = write_plugin(tmp_path, HOVER.format(
        step="if inputs.t_s > 1: raise KeyError('no such obstacle')", sample="pass"))
    r = ofnsim.run(CASE1, FAST + ['guidance={plugin: "%s"}' % target])
    assert r.status == "error"
    assert "KeyError" in r.summary["error"]["message"]
    assert "no such obstacle" in r.summary["error"]["message"]
    target = write_plugin(tmp_path, HOVER.format(step="pass", sample="if t > 1: 1 / 0"))
    r = ofnsim.run(CASE1, FAST + ['guidance={plugin: "%s"}' % target])
    assert r.status == "error" and "non-finite command" in r.summary["error"]["message"]
    ev = [e for e in r.events if e["type"] == "python_error"]
    assert ev and "ZeroDivisionError" in ev[0]["message"]
    target = write_plugin(tmp_path, HOVER.format(step="return 'yes'", sample="pass"))
    r = ofnsim.run(CASE1, FAST + ['guidance={plugin: "%s"}' % target])
    assert r.status == "error" and "expected None, 0" in r.summary["error"]["message"]


def test_the_plugin_sees_the_inputs_of_the_interface(tmp_path):
    target = write_plugin(tmp_path, """
        import numpy as np
        SEEN = []
        class P:
            def __init__(self, config):
                self.config = config
                self.start = config["mission"]["start"]
                self.n = 0
            def step(self, inputs):
                assert inputs.nav.p_W.shape == (3,) and inputs.nav.q_WB.shape == (4,)
                assert inputs.points.dtype.names[0] == "t_s"
                self.n += 1
            def sample(self, t):
                return {"p_W": self.start}
            def log_columns(self):
                return ["steps"]
            def log_values(self):
                return [self.n]
            def summary(self):
                return {"steps": self.n, "period": self.config["run"]["guidance_period_s"],
                        "key": self.config["guidance"]["my_key"]}
    """)
    r = ofnsim.run(CASE1, FAST + ["run.duration=3 s",
                                  'guidance={plugin: "%s", my_key: 7}' % target])
    assert r.status == "timeout"
    # 3 s at 10 Hz: steps at t = 0, 0.1, ..., 2.9 s.
    assert r.summary["guidance"] == {"steps": 30, "period": 0.1, "key": 7}
    assert r["guidance_steps"][-1] == 30


def test_a_plugin_taking_the_host_writes_events_and_files(tmp_path):
    target = write_plugin(tmp_path, """
        import os
        class P:
            def __init__(self, config, host):
                self.host = host
                self.start = config["mission"]["start"]
            def step(self, inputs):
                if inputs.t_s == 0.5:
                    self.host.event({"type": "replanned", "reason": "test"})
                    os.makedirs(self.host.output_dir(), exist_ok=True)
                    with open(os.path.join(self.host.output_dir(), "note.txt"), "w") as f:
                        f.write("mine")
            def sample(self, t):
                return (self.start, [0, 0, 0], [0, 0, 0], 0.0, 0.0)
    """)
    for program in (False, True):
        out = tmp_path / ("cli" if program else "py")
        sets = FAST + ["run.duration=1 s", 'guidance={plugin: "%s"}' % target]
        if program:
            assert cli("run", CASE1, *sum((["--set", s] for s in sets), []), "--out", out,
                       "-q").returncode == 0
            r = ofnsim.load(out)
        else:
            r = ofnsim.run(CASE1, sets, out=out)
        assert r.status == "timeout"
        ev = [e for e in r.events if e["type"] == "replanned"]
        assert ev == [{"t_s": 0.5, "tick": 50, "source": "guidance", "type": "replanned",
                       "reason": "test"}]
        assert (out / "guidance" / "note.txt").read_text() == "mine"
        # The plug-in's file is the run's: listed in the folder's manifest.
        assert "guidance/note.txt" in (out / ".ofnsim-manifest.json").read_text()
