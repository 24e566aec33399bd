// Mesh files (load_mesh_file): checks before the import (regular file, size, declared element
// counts), and the assimp import in the helper program ofnsim-mesh-import with resource limits
// (the import itself and the helper's reply: mesh_import.cpp, mesh_import.h).
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <vector>

#include "core/interrupt.h"
#include "core/process.h"
#include "core/read_file.h"
#include "scenes/mesh_import.h"
#include "scenes/scene.h"

namespace ofn::scenes {

namespace {

// Largest mesh file read (a 5-million-triangle binary STL is 250 MB).
constexpr std::uintmax_t kMaxMeshFileBytes = std::uintmax_t{1} << 30;

// assimp allocates the element counts that PLY and OFF headers declare before it reads the
// elements, so a few bytes claiming 2e9 vertices exhaust memory (found by fuzz_mesh). Every
// element takes at least one byte of the file: a header declaring more elements than the file
// has bytes is rejected before assimp sees it. Returns "" or the reason.
std::string check_declared_counts(const std::filesystem::path& path, std::uintmax_t size) {
  std::ifstream in(path, std::ios::binary);
  std::string head(4096, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(in.gcount()));
  auto too_many = [&](const std::string& token) -> bool {
    char* end = nullptr;
    const unsigned long long n = std::strtoull(token.c_str(), &end, 10);
    return token.empty() || token[0] == '-' || *end != '\0' || n > size;
  };
  std::istringstream lines(head);
  std::string line;
  if (head.rfind("ply", 0) == 0) {
    // assimp 5.2 also loops forever on some malformed PLY headers (fuzz_mesh): accept only
    // the header lines of the PLY format, ending with end_header.
    bool ended = false;
    std::getline(lines, line);  // "ply"
    while (!ended && std::getline(lines, line)) {
      if (!line.empty() && line.back() == '\r') line.pop_back();
      std::istringstream w(line);
      std::string kw, name, count, extra;
      w >> kw;
      if (kw == "end_header") {
        ended = true;
      } else if (kw == "element") {
        if (!(w >> name >> count) || (w >> extra))
          return "malformed PLY header line '" + line + "'";
        if (too_many(count))
          return "its PLY header declares " + count + " " + name + " elements in a file of " +
                 std::to_string(size) + " bytes";
      } else if (kw == "property") {
        std::vector<std::string> t;
        for (std::string x; w >> x;) t.push_back(x);
        if (!(t.size() == 2 || (t.size() == 4 && t[0] == "list")))
          return "malformed PLY header line '" + line + "'";
      } else if (kw != "format" && kw != "comment" && kw != "obj_info") {
        return "malformed PLY header line '" + line + "'";
      }
    }
    if (!ended) return "PLY header without end_header in its first 4096 bytes";
  } else if (head.find("OFF") != std::string::npos && head.find("OFF") < 8) {
    std::getline(lines, line);  // the OFF keyword (COFF, NOFF, ...), maybe followed by counts
    std::istringstream first(line);
    std::string kw, nv, nf;
    first >> kw;
    if (!(first >> nv >> nf)) {
      while (std::getline(lines, line)) {
        std::istringstream w(line);
        if ((w >> nv) && nv[0] != '#') {
          w >> nf;
          break;
        }
        nv.clear();
      }
    }
    for (const std::string& c : {nv, nf})
      if (!c.empty() && too_many(c))
        return "its OFF header declares " + c + " elements in a file of " + std::to_string(size) +
               " bytes";
  }
  return "";
}

}  // namespace

namespace {

MeshImportLimits g_limits;
bool g_in_process = false;  // set_mesh_import_in_process (the fuzz campaign only)

// ---- the import in a helper process ------------------------------------------------------
// assimp runs in the helper program ofnsim-mesh-import (scenes/mesh_import/main.cpp), started
// by core::start_process (exec right after fork) under the MeshImportLimits; its reply comes
// back through a pipe (scenes/mesh_import.h). A crash, a hang or an allocation failure in
// assimp becomes a clear error naming the file instead of taking the whole run down.

bool is_executable_file(const std::filesystem::path& p) {
  std::error_code ec;
  return std::filesystem::is_regular_file(p, ec) && ::access(p.c_str(), X_OK) == 0;
}

// The helper: $OFN_MESH_IMPORTER if set (nothing else is tried then), else next to this
// executable (the ofnsim program, built or installed), else the build tree's (test, fuzz and
// benchmark programs and the Python module of the build tree). Throws MeshReadError (`what`
// prefixed) if there is none.
std::string mesh_importer_program(const std::string& what) {
  if (const char* env = std::getenv(kMeshImporterEnv); env && *env) {
    if (!is_executable_file(env))
      throw MeshReadError(what + "the mesh importer " + kMeshImporterEnv + "=" + env +
                          " is not an executable file");
    return env;
  }
  std::string looked;
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  std::vector<std::filesystem::path> candidates;
  if (!ec) candidates.push_back(exe.parent_path() / kMeshImporterName);
#ifdef OFN_MESH_IMPORTER_BUILD_PATH
  candidates.emplace_back(OFN_MESH_IMPORTER_BUILD_PATH);
#endif
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    if (is_executable_file(candidates[i])) return candidates[i].string();
    if (i == 0 || candidates[i] != candidates[0])
      looked += (looked.empty() ? "" : ", ") + candidates[i].string();
  }
  throw MeshReadError(what + "the mesh importer program " + kMeshImporterName +
                      " was not found (looked for " + looked + "; set " + kMeshImporterEnv +
                      " to its path)");
}

// How a read of the helper's reply ended.
enum class ReadEnd { kDone, kEof, kTimeout, kInterrupted };

// Reads exactly n bytes into dst, waking at least every 0.2 s to honour an interrupt.
ReadEnd read_exact(int fd, char* dst, std::size_t n,
                   std::chrono::steady_clock::time_point deadline) {
  while (n > 0) {
    if (core::interrupt_flag().load() != 0) return ReadEnd::kInterrupted;
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
                          deadline - std::chrono::steady_clock::now())
                          .count();
    if (left <= 0) return ReadEnd::kTimeout;
    pollfd p{fd, POLLIN, 0};
    const int r = ::poll(&p, 1, static_cast<int>(std::min<long long>(left, 200)));
    if (r == 0 || (r < 0 && errno == EINTR)) continue;  // the deadline is checked above
    if (r < 0) return ReadEnd::kEof;                    // error: like EOF (the status tells)
    const ssize_t got = ::read(fd, dst, n);
    if (got < 0 && errno == EINTR) continue;
    if (got <= 0) return ReadEnd::kEof;
    dst += got;
    n -= static_cast<std::size_t>(got);
  }
  return ReadEnd::kDone;
}

// The helper's reply, read and checked. `garbled` is set (and the rest unset) when the reply is
// not one: the reason, for the message.
struct Reply {
  ReadEnd end = ReadEnd::kDone;
  std::string garbled;
  bool is_error = false;
  std::string message;
  MeshData mesh;
};

Reply read_reply(int fd, double timeout_s) {
  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                            std::chrono::duration<double>(timeout_s));
  Reply r;
  MeshReplyHeader h{};
  if ((r.end = read_exact(fd, reinterpret_cast<char*>(&h), sizeof h, deadline)) != ReadEnd::kDone) {
    r.garbled = "no complete reply header";
    return r;
  }
  if (std::memcmp(h.magic, kMeshReplyMagic, sizeof h.magic) != 0 || h.reserved != 0) {
    r.garbled = "not a reply header";
    return r;
  }
  // The payload's size, bounded before anything is allocated: no more triangles than a scene
  // may hold, indices that fit in 32 bits, and no more bytes than the importer's memory budget
  // (it had to hold them).
  std::uint64_t payload = 0;
  if (h.kind == kMeshReplyMesh) {
    const std::uint64_t nv = h.count_a, nt = h.count_b;
    if (nt == 0 || nt > kMaxSceneTriangles || nv == 0 || nv > 0xffffffffULL ||
        nv * 3 * sizeof(double) + nt * 3 * sizeof(std::uint32_t) > g_limits.memory_bytes) {
      r.garbled = "a header declaring " + std::to_string(nv) + " vertices and " +
                  std::to_string(nt) + " triangles";
      return r;
    }
    payload = nv * 3 * sizeof(double) + nt * 3 * sizeof(std::uint32_t);
  } else if (h.kind == kMeshReplyError) {
    if (h.count_a == 0 || h.count_a > kMaxMeshReplyMessageBytes || h.count_b != 0) {
      r.garbled = "an error of " + std::to_string(h.count_a) + " bytes";
      return r;
    }
    payload = h.count_a;
  } else {
    r.garbled = "a reply of unknown kind " + std::to_string(h.kind);
    return r;
  }
  std::string bytes(static_cast<std::size_t>(payload), '\0');
  if ((r.end = read_exact(fd, bytes.data(), bytes.size(), deadline)) != ReadEnd::kDone) {
    r.garbled = "a reply shorter than its header declares";
    return r;
  }
  char extra = 0;
  if ((r.end = read_exact(fd, &extra, 1, deadline)) != ReadEnd::kEof) {
    if (r.end == ReadEnd::kDone) r.garbled = "more bytes than its header declares";
    return r;
  }
  r.end = ReadEnd::kDone;
  if (h.kind == kMeshReplyError) {
    r.is_error = true;
    r.message = std::move(bytes);
    return r;
  }
  MeshData& m = r.mesh;
  m.vertices.resize(h.count_a);
  m.triangles.resize(h.count_b);
  const char* p = bytes.data();
  for (auto& v : m.vertices) {
    std::memcpy(v.data(), p, 3 * sizeof(double));
    p += 3 * sizeof(double);
    if (!v.allFinite()) {
      r.garbled = "a non-finite vertex";
      return r;
    }
  }
  std::memcpy(m.triangles.data(), p, m.triangles.size() * sizeof(m.triangles[0]));
  for (const auto& t : m.triangles)
    for (std::uint32_t i : t)
      if (i >= m.vertices.size()) {
        r.garbled = "a vertex index out of range";
        return r;
      }
  return r;
}

// Runs the import in the helper program; the result, or MeshReadError. In-process only when a
// test asked for it (set_mesh_import_in_process); a pipe that cannot be made is an error, never
// a silent import without the helper's isolation and limits.
MeshData import_isolated(const std::filesystem::path& path) {
  if (g_in_process) return import_mesh_in_process(path);
  const std::string what = "cannot read mesh file " + path.string() + ": ";
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0)
    throw MeshReadError(what + "no pipe for the mesh reader's reply (" + std::strerror(errno) +
                        ")");
  pid_t pid = -1;
  try {
    core::ProcessOptions po;
    po.stdout_fd = fds[1];
    sigset_t none;
    sigemptyset(&none);
    po.signal_mask = &none;  // SIGXCPU and the crash signals act even if this thread blocks them
    po.die_with_parent = true;
    pid = core::start_process(
        {mesh_importer_program(what), "--cpu-seconds", std::to_string(g_limits.cpu_seconds),
         "--memory-bytes", std::to_string(g_limits.memory_bytes), "--", path.string()},
        po);
  } catch (const core::SpawnError& e) {
    ::close(fds[0]);
    ::close(fds[1]);
    throw MeshReadError(what + "the mesh reader could not be started (" + e.what() + ")");
  } catch (...) {
    ::close(fds[0]);
    ::close(fds[1]);
    throw;
  }
  ::close(fds[1]);
  const double timeout_s = 2.0 * g_limits.cpu_seconds + 30.0;
  Reply r = read_reply(fds[0], timeout_s);
  ::close(fds[0]);
  // Not at the end of a well-formed reply: the helper may still run (a loop, a flood of bytes).
  const bool killed = r.end != ReadEnd::kDone && r.end != ReadEnd::kEof;
  const bool killed_garbled = r.end == ReadEnd::kDone && !r.garbled.empty();
  if (killed || killed_garbled) ::kill(pid, SIGKILL);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  core::throw_if_interrupted("reading a mesh file");
  if (r.end == ReadEnd::kTimeout)
    throw MeshReadError(what + "the mesh reader (assimp) did not finish in " +
                        std::to_string(static_cast<int>(timeout_s)) + " s");
  if (killed_garbled)
    throw MeshReadError(what + "garbled reply from the mesh reader (" + r.garbled + ")");
  if (WIFSIGNALED(status)) {
    const int sig = WTERMSIG(status);
    if (sig == SIGXCPU)
      throw MeshReadError(what + "the mesh reader (assimp) used more than " +
                          std::to_string(g_limits.cpu_seconds) + " s of CPU time");
    throw MeshReadError(what + "the mesh reader (assimp) crashed on it (signal " +
                        std::to_string(sig) + ", " + ::strsignal(sig) +
                        "); the file is malformed or uses a feature assimp cannot read");
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw MeshReadError(what + "the mesh reader (assimp) failed (exit status " +
                        std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) + ")");
  if (!r.garbled.empty())
    throw MeshReadError(what + "garbled reply from the mesh reader (" + r.garbled + ")");
  if (r.is_error) throw MeshReadError(r.message);
  return std::move(r.mesh);
}

}  // namespace

void set_mesh_import_limits(const MeshImportLimits& limits) {
  g_limits = limits;
}

MeshImportLimits mesh_import_limits() {
  return g_limits;
}

void set_mesh_import_in_process(bool on) {
  g_in_process = on;
}

MeshData load_mesh_file(const std::filesystem::path& path, const core::SourceLoc& where,
                        const std::string& key) {
  std::error_code ec;
  if (const core::Status st = core::is_readable_regular_file(path); !st)
    throw core::ConfigError(
        where, key,
        (st.what == "not found" ? "mesh file not found" : "mesh file: " + st.what) + ": " +
            path.string());
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec || size > kMaxMeshFileBytes)
    throw core::ConfigError(where, key,
                            "mesh file " + path.string() + " is larger than " +
                                std::to_string(kMaxMeshFileBytes) + " bytes");
  if (const std::string why = check_declared_counts(path, size); !why.empty())
    throw core::ConfigError(where, key, "cannot read mesh file " + path.string() + ": " + why);
  try {
    return import_isolated(path);
  } catch (const MeshReadError& e) {
    throw core::ConfigError(where, key, e.what());
  }
}

}  // namespace ofn::scenes
