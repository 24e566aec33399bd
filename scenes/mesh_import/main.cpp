// ofnsim-mesh-import: the helper program that imports one mesh file with assimp for
// scenes::load_mesh_file, under a CPU-time and an address-space limit, and writes the triangles
// (or the error) to its standard output in the reply format of scenes/mesh_import.h.
//
//   ofnsim-mesh-import --cpu-seconds N --memory-bytes M [--] FILE
//
// assimp 5.2 (Debian 12) crashes (SEGV), aborts, loops or exhausts memory on some malformed
// files that pass every header check of load_mesh_file (fuzz_mesh keeps finding new ones inside
// its importers). In a process of its own, started by exec (core::start_process) rather than
// forked from a possibly multi-threaded ofnsim, a crash, a hang or an allocation failure inside
// assimp is only this program's end, which the caller reports as an error naming the file.
#include <sys/resource.h>
#include <unistd.h>

#include <charconv>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <new>
#include <string>
#include <string_view>

#include "scenes/mesh_import.h"

namespace {

template <class T>
bool parse_number(std::string_view s, T& out) {
  const auto r = std::from_chars(s.data(), s.data() + s.size(), out);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

int usage(const char* msg) {
  std::fprintf(stderr,
               "ofnsim-mesh-import: %s\nusage: ofnsim-mesh-import --cpu-seconds N --memory-bytes M "
               "[--] FILE\n(the mesh importer that ofnsim starts; it writes a binary reply to "
               "standard output)\n",
               msg);
  return 2;
}

// The limits: CPU time, and the address space this process has mapped now (huge under
// AddressSanitizer) plus the budget, so the limit means "this much more".
void set_limits(int cpu_seconds, unsigned long long memory_bytes) {
  rlimit cpu{};
  cpu.rlim_cur = cpu.rlim_max = static_cast<rlim_t>(cpu_seconds);
  ::setrlimit(RLIMIT_CPU, &cpu);
  std::ifstream statm("/proc/self/statm");
  unsigned long long pages = 0;
  if (statm >> pages) {
    const auto page = static_cast<unsigned long long>(::sysconf(_SC_PAGESIZE));
    rlimit as{};
    as.rlim_cur = as.rlim_max = static_cast<rlim_t>(pages * page + memory_bytes);
    ::setrlimit(RLIMIT_AS, &as);
  }
}

}  // namespace

int main(int argc, char** argv) {
  int cpu_seconds = -1;
  unsigned long long memory_bytes = 0;
  bool have_memory = false;
  std::string file;
  for (int i = 1; i < argc; ++i) {
    const std::string_view a = argv[i];
    if ((a == "--cpu-seconds" || a == "--memory-bytes") && i + 1 < argc) {
      const std::string_view v = argv[++i];
      const bool ok = a == "--cpu-seconds" ? parse_number(v, cpu_seconds) && cpu_seconds > 0
                                           : (have_memory = parse_number(v, memory_bytes));
      if (!ok) return usage("bad number");
    } else if (a == "--" && i + 2 == argc) {
      file = argv[++i];
    } else if (!a.empty() && a[0] != '-' && i + 1 == argc) {
      file = argv[i];
    } else {
      return usage(a == "--help" ? "help" : "bad arguments");
    }
  }
  if (cpu_seconds <= 0 || !have_memory || file.empty()) return usage("missing arguments");

  // The reply goes to the standard output as it was; anything else that would write to fd 1
  // (a library's message) goes to the standard error instead, so it cannot corrupt the reply.
  const int out = ::dup(1);
  if (out < 0 || ::dup2(2, 1) < 0) return 3;
  for (int sig : {SIGSEGV, SIGBUS, SIGILL, SIGFPE, SIGABRT, SIGXCPU}) std::signal(sig, SIG_DFL);
  set_limits(cpu_seconds, memory_bytes);

  bool ok = false;
  try {
    ok = ofn::scenes::write_mesh_reply(out, ofn::scenes::import_mesh_in_process(file));
  } catch (const ofn::scenes::MeshReadError& e) {
    ok = ofn::scenes::write_mesh_error_reply(out, e.what());
  } catch (const std::bad_alloc&) {
    ok = ofn::scenes::write_mesh_error_reply(
        out, "cannot read mesh file " + file + ": the mesh reader ran out of memory (limit " +
                 std::to_string(memory_bytes >> 20) + " MiB)");
  } catch (...) {
    ::_exit(4);
  }
  // _exit: no exit-time work after the import (LeakSanitizer's check in the sanitizer builds
  // would report assimp 5.2's leaks on some malformed files and change the exit status).
  ::_exit(ok ? 0 : 3);
}
