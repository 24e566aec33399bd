"""ofnsim.sweep: the rows of runs.csv, as the program's sweep writes them."""

import csv

import ofnsim
from conftest import cli

SPEC = "scripts/sweeps/case1_speed.yaml"


def test_sweep_returns_the_rows_of_runs_csv(tmp_path):
    rows = ofnsim.sweep(SPEC, out=tmp_path / "py", jobs=2)
    p = cli("sweep", SPEC, "--out", tmp_path / "cli", "--jobs", 2, "-q")
    assert p.returncode == 0, p.stderr
    with open(tmp_path / "cli" / "runs.csv", newline="") as f:
        expected = list(csv.DictReader(f))
    assert len(rows) == len(expected) == 12
    for r, e in zip(rows, expected):
        assert list(r) == list(e)
        for k in e:
            if k in ("wall_time_s", "realtime_factor"):
                continue
            v = r[k]
            assert (v is None and e[k] == "") or str(v) == e[k] or float(v) == float(e[k]), k
    assert rows[0]["status"] == "arrived" and isinstance(rows[0]["time_to_goal_s"], float)
    assert rows[0]["guidance.cruise_speed_mps"] == 1.524
    assert (tmp_path / "py" / "runs.csv").read_bytes() == (tmp_path / "cli" / "runs.csv").read_bytes()
