// Mesh files (load_mesh_file): checks before the import (regular file, size, declared element
// counts), the assimp import, and its isolation in a child process with resource limits.
#include "scenes/scene.h"

#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <assimp/DefaultIOSystem.h>
#include <algorithm>
#include <assimp/Importer.hpp>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

#include "core/interrupt.h"
#include "core/read_file.h"

#include <fcntl.h>
#include <poll.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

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

struct MeshReadError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// assimp's file access, limited to regular files: a material library (OBJ `mtllib`) or an
// external buffer naming a FIFO or a device would block the import, or never end. assimp then
// treats the file as missing (an OBJ's materials are optional).
class RegularFilesOnly : public Assimp::DefaultIOSystem {
 public:
  // DefaultIOSystem::Exists fopen()s the file, which blocks on a FIFO as well.
  bool Exists(const char* file) const override {
    return file && core::is_readable_regular_file(file, nullptr);
  }
  Assimp::IOStream* Open(const char* file, const char* mode = "rb") override {
    if (!file || !core::is_readable_regular_file(file, nullptr)) return nullptr;
    return Assimp::DefaultIOSystem::Open(file, mode);
  }
};

// The assimp part of load_mesh_file; throws MeshReadError with the reason.
MeshData import_with_assimp(const std::filesystem::path& path) {
  Assimp::Importer imp;
  imp.SetIOHandler(new RegularFilesOnly);  // the importer owns and deletes it
  imp.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  // Read, check the faces, then post-process: assimp 5.2's post-processing asserts (aborts) on
  // faces an importer left malformed (found by fuzz_mesh: an OFF file with a bad index).
  const aiScene* sc = imp.ReadFile(path.string(), 0);
  if (!sc)
    throw MeshReadError(std::string("cannot read mesh file ") + path.string() + ": " +
                        imp.GetErrorString());
  for (unsigned mi = 0; mi < sc->mNumMeshes; ++mi) {
    const aiMesh* mesh = sc->mMeshes[mi];
    if (!mesh) continue;
    for (unsigned fi = 0; fi < mesh->mNumFaces; ++fi) {
      const aiFace& f = mesh->mFaces[fi];
      bool ok = f.mNumIndices > 0 && f.mIndices != nullptr;
      for (unsigned k = 0; ok && k < f.mNumIndices; ++k) ok = f.mIndices[k] < mesh->mNumVertices;
      if (!ok)
        throw MeshReadError("cannot read mesh file " + path.string() + ": face " +
                            std::to_string(fi) + " has no or out-of-range vertex indices");
    }
  }
  sc = imp.ApplyPostProcessing(aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                               aiProcess_PreTransformVertices | aiProcess_SortByPType);
  if (!sc)
    throw MeshReadError(std::string("cannot read mesh file ") + path.string() + ": " +
                        imp.GetErrorString());
  MeshData m;
  std::size_t dropped = 0;
  for (unsigned mi = 0; mi < sc->mNumMeshes; ++mi) {
    const aiMesh* mesh = sc->mMeshes[mi];
    const auto base = static_cast<std::uint32_t>(m.vertices.size());
    for (unsigned vi = 0; vi < mesh->mNumVertices; ++vi) {
      const aiVector3D& v = mesh->mVertices[vi];
      const Eigen::Vector3d p(v.x, v.y, v.z);
      if (!p.allFinite())
        throw MeshReadError("mesh file " + path.string() + " has a non-finite vertex");
      m.vertices.push_back(p);
    }
    for (unsigned fi = 0; fi < mesh->mNumFaces; ++fi) {
      const aiFace& f = mesh->mFaces[fi];
      if (f.mNumIndices != 3) continue;
      const std::array<std::uint32_t, 3> t{base + f.mIndices[0], base + f.mIndices[1],
                                           base + f.mIndices[2]};
      const Eigen::Vector3d& a = m.vertices[t[0]];
      const Eigen::Vector3d n = (m.vertices[t[1]] - a).cross(m.vertices[t[2]] - a);
      if (!(n.norm() > 1e-18)) {  // zero-area triangle
        ++dropped;
        continue;
      }
      m.triangles.push_back(t);
      if (m.triangles.size() > kMaxSceneTriangles)
        throw MeshReadError("mesh file " + path.string() + " has more than " +
                            std::to_string(kMaxSceneTriangles) + " triangles");
    }
  }
  if (m.triangles.empty())
    throw MeshReadError("mesh file " + path.string() + " has no triangles" +
                        (dropped ? " (only zero-area ones)" : ""));
  return m;
}

MeshImportLimits g_limits;

// ---- child-process isolation ------------------------------------------------------------
// assimp 5.2 (Debian 12) crashes (SEGV), aborts, loops or exhausts memory on some malformed
// files that pass every header check above (fuzz_mesh keeps finding new ones inside its
// importers). The import therefore runs in a forked child with a CPU-time and an address-space
// limit; the child sends the triangles back through a pipe. A crash, a hang or an allocation
// failure in assimp becomes a clear error naming the file instead of taking the whole run down.

bool write_all(int fd, const void* data, std::size_t n) {
  const char* p = static_cast<const char*>(data);
  while (n > 0) {
    const ssize_t w = ::write(fd, p, n);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) return false;
    p += w;
    n -= static_cast<std::size_t>(w);
  }
  return true;
}

// The child: import, then send 'O' + counts + data, or 'E' + message. Never returns.
[[noreturn]] void import_child(const std::filesystem::path& path, int fd) {
  for (int sig : {SIGSEGV, SIGBUS, SIGILL, SIGFPE, SIGABRT}) std::signal(sig, SIG_DFL);
  rlimit cpu{};
  cpu.rlim_cur = cpu.rlim_max = static_cast<rlim_t>(g_limits.cpu_seconds);
  ::setrlimit(RLIMIT_CPU, &cpu);
  // Address space: what the process has mapped now (huge under AddressSanitizer) plus the
  // budget, so the limit means "this much more".
  {
    std::ifstream statm("/proc/self/statm");
    unsigned long long pages = 0;
    if (statm >> pages) {
      const auto page = static_cast<unsigned long long>(::sysconf(_SC_PAGESIZE));
      rlimit as{};
      as.rlim_cur = as.rlim_max = static_cast<rlim_t>(pages * page + g_limits.memory_bytes);
      ::setrlimit(RLIMIT_AS, &as);
    }
  }
  int rc = 0;
  try {
    const MeshData m = import_with_assimp(path);
    const std::uint64_t nv = m.vertices.size(), nt = m.triangles.size();
    const char tag = 'O';
    bool ok =
        write_all(fd, &tag, 1) && write_all(fd, &nv, sizeof nv) && write_all(fd, &nt, sizeof nt);
    for (const Eigen::Vector3d& v : m.vertices)
      ok = ok && write_all(fd, v.data(), 3 * sizeof(double));
    ok = ok && write_all(fd, m.triangles.data(), m.triangles.size() * sizeof(m.triangles[0]));
    rc = ok ? 0 : 3;
  } catch (const MeshReadError& e) {
    const std::string msg = std::string("E") + e.what();
    rc = write_all(fd, msg.data(), msg.size()) ? 0 : 3;
  } catch (const std::bad_alloc&) {
    const std::string msg = "Ecannot read mesh file " + path.string() +
                            ": the mesh reader ran out of memory (limit " +
                            std::to_string(g_limits.memory_bytes >> 20) + " MiB)";
    rc = write_all(fd, msg.data(), msg.size()) ? 0 : 3;
  } catch (...) {
    rc = 4;
  }
  ::close(fd);
  ::_exit(rc);  // no atexit handlers, no flushing of the parent's buffers
}

// Reads the child's whole output; false on a wall-clock timeout.
bool read_all(int fd, std::string& out, double timeout_s) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  char buf[1 << 16];
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
                          deadline - std::chrono::steady_clock::now())
                          .count();
    if (left <= 0) return false;
    // Wake at least every 0.2 s to honour an interrupt (the caller kills the child).
    if (core::interrupt_flag().load() != 0) return false;
    pollfd p{fd, POLLIN, 0};
    const int r = ::poll(&p, 1, static_cast<int>(std::min<long long>(left, 200)));
    if (r == 0 || (r < 0 && errno == EINTR)) continue;  // the deadline is checked above
    if (r < 0) return true;                             // error: treat like EOF (the status tells)
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return true;
    out.append(buf, static_cast<std::size_t>(n));
  }
}

// Runs import_with_assimp in a child; the result, or MeshReadError. If the child cannot be
// created (fork fails), imports in this process.
MeshData import_isolated(const std::filesystem::path& path) {
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) return import_with_assimp(path);
  std::fflush(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    return import_with_assimp(path);
  }
  if (pid == 0) {
    ::close(fds[0]);
    import_child(path, fds[1]);
  }
  ::close(fds[1]);
  std::string out;
  const bool finished = read_all(fds[0], out, 2.0 * g_limits.cpu_seconds + 30.0);
  ::close(fds[0]);
  if (!finished) ::kill(pid, SIGKILL);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  core::throw_if_interrupted("reading a mesh file");
  const std::string what = "cannot read mesh file " + path.string() + ": ";
  if (!finished)
    throw MeshReadError(what + "the mesh reader (assimp) did not finish in " +
                        std::to_string(static_cast<int>(2.0 * g_limits.cpu_seconds + 30.0)) + " s");
  if (WIFSIGNALED(status)) {
    const int sig = WTERMSIG(status);
    if (sig == SIGXCPU)
      throw MeshReadError(what + "the mesh reader (assimp) used more than " +
                          std::to_string(g_limits.cpu_seconds) + " s of CPU time");
    throw MeshReadError(what + "the mesh reader (assimp) crashed on it (signal " +
                        std::to_string(sig) + ", " + ::strsignal(sig) +
                        "); the file is malformed or uses a feature assimp cannot read");
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0 || out.empty())
    throw MeshReadError(what + "the mesh reader (assimp) failed (exit status " +
                        std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) + ")");
  if (out[0] == 'E') throw MeshReadError(out.substr(1));
  std::uint64_t nv = 0, nt = 0;
  if (out[0] != 'O' || out.size() < 1 + 2 * sizeof(std::uint64_t))
    throw MeshReadError(what + "garbled reply from the mesh reader");
  std::memcpy(&nv, out.data() + 1, sizeof nv);
  std::memcpy(&nt, out.data() + 1 + sizeof nv, sizeof nt);
  const std::size_t head = 1 + 2 * sizeof(std::uint64_t);
  if (nv > out.size() || nt > out.size() ||
      out.size() != head + nv * 3 * sizeof(double) + nt * 3 * sizeof(std::uint32_t))
    throw MeshReadError(what + "garbled reply from the mesh reader");
  MeshData m;
  m.vertices.resize(nv);
  m.triangles.resize(nt);
  const char* p = out.data() + head;
  for (auto& v : m.vertices) {
    std::memcpy(v.data(), p, 3 * sizeof(double));
    p += 3 * sizeof(double);
  }
  std::memcpy(m.triangles.data(), p, nt * 3 * sizeof(std::uint32_t));
  for (const auto& t : m.triangles)
    for (std::uint32_t i : t)
      if (i >= nv) throw MeshReadError(what + "garbled reply from the mesh reader");
  return m;
}

}  // namespace

void set_mesh_import_limits(const MeshImportLimits& limits) {
  g_limits = limits;
}

MeshImportLimits mesh_import_limits() {
  return g_limits;
}

MeshData load_mesh_file(const std::filesystem::path& path, const core::SourceLoc& where,
                        const std::string& key) {
  std::error_code ec;
  if (std::string why; !core::is_readable_regular_file(path, &why))
    throw core::ConfigError(
        where, key,
        (why == "not found" ? "mesh file not found" : "mesh file: " + why) + ": " + path.string());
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
