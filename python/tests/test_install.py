"""`cmake --install` into a scratch prefix: the installed package imports and runs, the
installed program finds its Python plug-in library (PREFIX/lib/ofnsim), and both import mesh
files through the installed helper (PREFIX/bin/ofnsim-mesh-import)."""

import os
import subprocess
import sys


def test_the_installed_package_and_program_fly_a_python_plugin(tmp_path):
    prefix = tmp_path / "prefix"
    p = subprocess.run([os.environ["CMAKE_COMMAND"], "--install", os.environ["OFN_BUILD_DIR"],
                        "--prefix", str(prefix)], capture_output=True, text=True)
    assert p.returncode == 0, p.stdout + p.stderr
    site = prefix / os.environ["OFN_PYTHON_INSTALL_DIR"]
    example = prefix / "share/ofnsim/python/examples/potential_field.py"
    assert (site / "ofnsim" / "__init__.py").is_file() and example.is_file()
    plugin = 'guidance={plugin: "python:%s:PotentialField"}' % example
    code = ("import ofnsim; r = ofnsim.run('scenes/benchmark/run_case3.yaml', "
            f"[{plugin!r}, 'run.duration=4 s']); print(ofnsim.__file__, r.status)")
    env = dict(os.environ, PYTHONPATH=str(site))
    env.pop("OFNSIM_PYTHON_PLUGIN", None)
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env)
    assert p.returncode == 0, p.stderr
    assert p.stdout.split() == [str(site / "ofnsim" / "__init__.py"), "timeout"]
    p = subprocess.run([str(prefix / "bin/ofnsim"), "run", "scenes/benchmark/run_case3.yaml",
                        "--set", plugin, "--set", "run.duration=4 s", "--out",
                        str(tmp_path / "run"), "-q"], capture_output=True, text=True, env=env)
    assert p.returncode == 0, p.stderr
    assert '"status": "timeout"' in (tmp_path / "run" / "summary.json").read_text()
    # Mesh files: the installed program and the installed package import them through the
    # installed helper (bin/ofnsim-mesh-import); the package names it in OFN_MESH_IMPORTER.
    helper = prefix / "bin" / "ofnsim-mesh-import"
    assert helper.is_file()
    env.pop("OFN_MESH_IMPORTER", None)
    p = subprocess.run([str(prefix / "bin/ofnsim"), "validate", "scenes/village_course.yaml"],
                       capture_output=True, text=True, env=env)
    assert p.returncode == 0, p.stderr
    code = ("import os, ofnsim; ofnsim.Simulation('scenes/village_course.yaml', "
            "['run.duration=1 s']); print(os.environ['OFN_MESH_IMPORTER'])")
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env)
    assert p.returncode == 0, p.stderr
    assert p.stdout.strip() == str(helper)
