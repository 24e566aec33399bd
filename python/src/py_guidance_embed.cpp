// libofnsim_pyguidance.so: the Python guidance plug-in (py_guidance.h) as a shared-library
// plug-in, for the ofnsim program. The host loads it for `guidance.plugin: python:TARGET`
// (guidance/plugin_host.cpp). It links libpython and starts an interpreter on first use; in a
// process that already runs one (the Python package), it uses that one.
#include <dlfcn.h>

#include <mutex>

#include "py_guidance.h"

namespace {

void ensure_interpreter() {
  static std::once_flag once;
  std::call_once(once, [] {
    // Pin this library and libpython: the host dlcloses a plug-in with its last instance, and
    // an interpreter must not be unloaded under its own threads' state.
    Dl_info self{};
    if (::dladdr(reinterpret_cast<void*>(&ensure_interpreter), &self) && self.dli_fname)
      ::dlopen(self.dli_fname, RTLD_NOW | RTLD_NOLOAD | RTLD_NODELETE);
    if (Py_IsInitialized()) return;
    // Extension modules (numpy's) are not linked to libpython and expect its symbols in the
    // global scope, where an executable embedding Python has them: promote libpython there.
    Dl_info py{};
    if (::dladdr(reinterpret_cast<void*>(&Py_IsInitialized), &py) && py.dli_fname)
      ::dlopen(py.dli_fname, RTLD_NOW | RTLD_NOLOAD | RTLD_GLOBAL | RTLD_NODELETE);
    // No Python signal handlers: SIGINT stays ofnsim's (an orderly `interrupted` run).
    Py_InitializeEx(0);
    // As `python -m`: modules of the current folder are importable (python:mymodule.Class).
    PyRun_SimpleString("import os, sys\nsys.path.insert(0, os.getcwd())\n");
    // Every call of the plug-in takes the GIL itself (the host may call from several threads).
    PyEval_SaveThread();
  });
}

}  // namespace

extern "C" __attribute__((visibility("default"))) const ofn_guidance_api* ofn_guidance_plugin_v1(
    void) {
  ensure_interpreter();
  return ofn::python::python_guidance_api();
}
