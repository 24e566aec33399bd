// A guidance plug-in written in Python, flown through the C plug-in interface
// (ofnsim/guidance_plugin.h) like any shared-library plug-in: the same host, the same checks.
//
// `guidance.plugin: python:TARGET` names a class: `package.module.Class`, `package.module:Class`
// or `path/to/file.py:Class` (a relative path from the current folder). The host passes the
// target in the configuration JSON as "python": {"target": ...}. The class is instantiated with
// the configuration as a dict (`guidance`: the section without `plugin`, `mission`, `run`,
// `scene`, `python`) and called once per guidance tick (step) and per control tick (sample);
// docs/python.md describes the calls. Every call takes the GIL (a run started from Python
// releases it). A Python exception in step() ends the run with status error and its message;
// one in sample() gives a non-finite command, which ends the run the same way.
//
// The same code serves two hosts: the Python package (_ofnsim, in the process's interpreter:
// the host finds it as the built-in "python") and the ofnsim program (libofnsim_pyguidance.so,
// py_guidance_embed.cpp, which starts an interpreter on first use).
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cstddef>

#include "ofnsim/guidance_plugin.h"

namespace ofn::python {

/// The plug-in table (ABI version 1, name "python").
const ofn_guidance_api* python_guidance_api();

/// The numpy dtype of one LIDAR point, the memory layout of ofn_lidar_point: t_s, origin_W (3),
/// point_W (3), range, hit, object_class. Needs the GIL.
pybind11::dtype lidar_dtype();

/// A structured array (lidar_dtype) holding a copy of `n` points. Needs the GIL.
pybind11::array lidar_array(const ofn_lidar_point* points, std::size_t n);

}  // namespace ofn::python
