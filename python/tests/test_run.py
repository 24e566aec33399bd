"""ofnsim.run and ofnsim.load: the same files as `ofnsim run`, the results as arrays."""

import os

import numpy as np

import ofnsim
from conftest import assert_same_tree, cli

CASE1 = "scenes/benchmark/case1.yaml"
SETS = {"guidance.cruise_speed": "5 ft/s", "run.record_wall_time": False}


def test_run_writes_the_files_of_the_cli_byte_for_byte(tmp_path):
    p = cli("run", CASE1, "--set", "guidance.cruise_speed=5 ft/s", "--set",
            "run.record_wall_time=false", "--seed", 4, "--out", tmp_path / "cli", "-q")
    assert p.returncode == 0, p.stderr
    r = ofnsim.run(CASE1, SETS, seed=4, out=tmp_path / "py")
    assert_same_tree(tmp_path / "cli", tmp_path / "py")
    assert r.dir == str(tmp_path / "py")
    assert r.summary["seed"] == 4


def test_run_with_lidar_and_intoptoa_equals_the_cli(tmp_path):
    # The full stack of the benchmark (LIDAR, perception, INTOPTOA) on a short run.
    sets = ["run.duration=5 s", "run.record_wall_time=false"]
    p = cli("run", "scenes/benchmark/run_case3.yaml", *sum((["--set", s] for s in sets), []),
            "--out", tmp_path / "cli", "-q")
    assert p.returncode == 0, p.stderr
    r = ofnsim.run("scenes/benchmark/run_case3.yaml", sets, out=tmp_path / "py")
    assert_same_tree(tmp_path / "cli", tmp_path / "py")
    assert r.lidar is not None and len(r.lidar["range_m"]) > 0


def test_run_results_are_the_files_as_arrays(tmp_path):
    r = ofnsim.run(CASE1, SETS, out=tmp_path / "r")
    with open(tmp_path / "r" / "timeseries.csv") as f:
        header = f.readline().strip().split(",")
        rows = [line.strip().split(",") for line in f]
    assert r.columns == header
    assert len(r) == len(rows)
    # Every value is the file's number (shortest round-trip text: parsed back exactly).
    z = header.index("z_m")
    np.testing.assert_array_equal(r["z_m"], np.array([float(row[z]) for row in rows]))
    # 10 Hz log rows: t = k / 10 s.
    np.testing.assert_allclose(r["t_s"], np.arange(len(r)) * 0.1, atol=1e-9)
    assert r.units["z_m"] == "m" and r.units["vx_mps"] == "m/s" and r.units["t_s"] == "s"
    assert r.status == r.summary["status"] == "arrived"
    assert r.events[0]["type"] == "run_start" and r.events[-1]["type"] == "run_end"


def test_run_without_out_leaves_no_folder(tmp_path, monkeypatch):
    monkeypatch.setenv("TMPDIR", str(tmp_path))
    import tempfile

    monkeypatch.setattr(tempfile, "tempdir", None)
    r = ofnsim.run(CASE1, SETS)
    assert r.dir is None and r.status == "arrived" and len(r["x_m"]) > 100
    assert os.listdir(tmp_path) == []


def test_load_reads_a_cli_run(tmp_path):
    cli("run", CASE1, "--set", "run.record_wall_time=false", "--out", tmp_path / "c", "-q")
    a = ofnsim.load(tmp_path / "c")
    b = ofnsim.run(CASE1, {"run.record_wall_time": False})
    assert a.summary == b.summary
    assert a.columns == b.columns
    for c in a.columns:
        np.testing.assert_array_equal(a[c], b[c])


def test_a_dict_scenario_flies_as_the_same_file(tmp_path):
    d = {"scene": os.path.abspath(CASE1), "vehicle": {"model": "point_mass"}, "run": {"record_wall_time": False}}
    (tmp_path / "s.yaml").write_text(
        f"scene: {os.path.abspath(CASE1)}\nvehicle: {{model: point_mass}}\n"
        "run: {record_wall_time: false}\n")
    a = ofnsim.run(d, out=tmp_path / "a")
    b = ofnsim.run(tmp_path / "s.yaml", out=tmp_path / "b")
    assert (tmp_path / "a" / "timeseries.csv").read_bytes() == \
        (tmp_path / "b" / "timeseries.csv").read_bytes()
    # The same flight; the resolved scenario (so its hash) differs only in quoting: a dict's
    # strings come as JSON strings ("point_mass" where the file has point_mass).
    sa, sb = dict(a.summary), dict(b.summary)
    sa.pop("scenario_sha256"), sb.pop("scenario_sha256")
    assert sa == sb
    assert a.resolved_yaml.replace('"point_mass"', "point_mass") == b.resolved_yaml


def test_ctrl_c_interrupts_a_run_as_the_program(tmp_path):
    import signal
    import subprocess
    import sys
    import time

    out = tmp_path / "r"
    code = ("import ofnsim\ntry:\n"
            # Paced to the wall clock: the run lasts its 78 s of simulated time.
            f"    ofnsim.run({CASE1!r}, ['run.realtime=true'], out={str(out)!r})\n"
            "except KeyboardInterrupt:\n    print('KeyboardInterrupt')\n")
    p = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, text=True)
    # Wait until the run is under way (its resolved scenario is written when it begins).
    deadline = time.time() + 60
    while not (out / "scenario.resolved.yaml").exists() and time.time() < deadline:
        time.sleep(0.05)
    time.sleep(0.5)
    p.send_signal(signal.SIGINT)
    stdout, _ = p.communicate(timeout=120)
    assert stdout.strip() == "KeyboardInterrupt"
    r = ofnsim.load(out)
    # As `ofnsim run` interrupted: status interrupted, the files written, the event logged.
    assert r.status == "interrupted"
    assert any(e["type"] == "interrupted" for e in r.events)
    assert 0 < r.summary["sim_time_s"] < 20
