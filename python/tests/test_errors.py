"""Bad input raises ofnsim.ConfigError carrying the program's exit-2 message; nothing is
written."""

import os

import pytest

import ofnsim
from conftest import PLANNER, cli, cli_error

CASE1 = "scenes/benchmark/case1.yaml"


def test_a_bad_override_is_the_cli_message(tmp_path):
    expected = cli_error(cli("run", CASE1, "--set", "guidance.cruise_speed=fast", "--out",
                             tmp_path / "c"))
    with pytest.raises(ofnsim.ConfigError) as e:
        ofnsim.run(CASE1, {"guidance.cruise_speed": "fast"}, out=tmp_path / "p")
    assert str(e.value) == expected
    assert "guidance.cruise_speed" in str(e.value)
    assert not (tmp_path / "p").exists()


def test_a_bad_file_names_file_line_and_key(tmp_path):
    f = tmp_path / "bad.yaml"
    f.write_text(f"scene: {os.path.abspath(CASE1)}\nrun:\n  duration: -3 s\n")
    expected = cli_error(cli("run", f, "--out", tmp_path / "c"))
    with pytest.raises(ofnsim.ConfigError) as e:
        ofnsim.run(f, out=tmp_path / "p")
    assert str(e.value) == expected
    assert f"{f}:3:" in str(e.value) and "run.duration" in str(e.value)
    assert isinstance(e.value, ValueError)
    with pytest.raises(ofnsim.ConfigError) as e2:
        ofnsim.Simulation(f)
    assert str(e2.value) == expected


def test_a_missing_file_and_a_bad_dict():
    with pytest.raises(ofnsim.ConfigError, match="no_such_file"):
        ofnsim.run("no_such_file.yaml")
    with pytest.raises(ofnsim.ConfigError, match="<dict>.*run.duration"):
        ofnsim.run({"scene": CASE1, "run": {"duration": "ten"}})


def test_a_foreign_folder_is_refused_and_kept(tmp_path):
    out = tmp_path / "mine"
    out.mkdir()
    (out / "notes.txt").write_text("keep me")
    expected = cli_error(cli("run", CASE1, "--out", out))
    with pytest.raises(ofnsim.ConfigError) as e:
        ofnsim.run(CASE1, out=out)
    assert str(e.value) == expected
    assert os.listdir(out) == ["notes.txt"]


def test_a_python_plugin_that_fails_to_load_is_bad_input(tmp_path):
    for target, what in [("python:no_such_module.Planner", "No module named 'no_such_module'"),
                         ("python:python/examples/potential_field.py:Nope", "has no attribute"),
                         ("python:python/examples/nope.py:X", "not found")]:
        with pytest.raises(ofnsim.ConfigError, match="guidance.plugin") as e:
            ofnsim.run(CASE1, {"guidance": {"plugin": target}})
        assert what in str(e.value)
        # The program says the same (it flies python: plug-ins through its embedding library).
        s = "guidance={plugin: '%s'}" % target
        with pytest.raises(ofnsim.ConfigError) as e:
            ofnsim.run(CASE1, [s])
        assert cli_error(cli("run", CASE1, "--set", s, "--out", tmp_path / "c")) == str(e.value)
    with pytest.raises(ofnsim.ConfigError, match="unknown guidance keys: speeed"):
        ofnsim.run(CASE1, {"guidance": {"plugin": PLANNER, "speeed": 3}})


def test_bad_arguments_are_python_errors():
    with pytest.raises(ValueError, match="seed"):
        ofnsim.run(CASE1, seed=-1)
    with pytest.raises(TypeError):
        ofnsim.run(42)
