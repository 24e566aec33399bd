"""Shared helpers of the Python package's tests (run by ctest: cmake/OfnHelpers.cmake ofn_pytest,
from the source folder, PYTHONPATH=build/python, OFNSIM=the built program)."""

import filecmp
import os
import subprocess

import pytest

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
PLANNER = "python:python/examples/potential_field.py:PotentialField"


@pytest.fixture(autouse=True)
def _in_source_folder(monkeypatch):
    # Scenario paths in the tests are relative to the source folder, as in the README.
    monkeypatch.chdir(ROOT)


def ofnsim_exe():
    exe = os.environ.get("OFNSIM") or os.path.join(ROOT, "build", "ofnsim")
    assert os.path.exists(exe), f"the ofnsim program is not at {exe}"
    return exe


def cli(*args):
    """Runs the ofnsim program; returns the CompletedProcess (text output)."""
    return subprocess.run([ofnsim_exe(), *map(str, args)], capture_output=True, text=True)


def cli_error(proc):
    """The message of an exit-2 error, without the "ofnsim: error: " prefix."""
    assert proc.returncode == 2, proc.stderr
    line = proc.stderr.strip().splitlines()[-1]
    prefix = "ofnsim: error: "
    assert line.startswith(prefix), line
    return line[len(prefix):]


def tree_files(folder):
    out = []
    for d, _, files in os.walk(folder):
        out += [os.path.relpath(os.path.join(d, f), folder) for f in files]
    return sorted(out)


def assert_same_tree(a, b):
    """Both folders hold the same files with the same bytes."""
    fa, fb = tree_files(a), tree_files(b)
    assert fa == fb
    _, mismatch, errors = filecmp.cmpfiles(a, b, fa, shallow=False)
    assert not mismatch and not errors, f"differ: {mismatch} {errors}"
