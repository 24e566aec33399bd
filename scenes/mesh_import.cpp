// The assimp import of a mesh file (import_mesh_in_process) and the helper program's reply
// (write_mesh_reply); scenes/mesh_import.h describes the reply.
#include "scenes/mesh_import.h"

#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <unistd.h>

#include <assimp/DefaultIOSystem.h>
#include <algorithm>
#include <array>
#include <assimp/Importer.hpp>
#include <cerrno>
#include <cstring>

#include "core/read_file.h"

namespace ofn::scenes {

namespace {

// assimp's file access, limited to regular files: a material library (OBJ `mtllib`) or an
// external buffer naming a FIFO or a device would block the import, or never end. assimp then
// treats the file as missing (an OBJ's materials are optional).
class RegularFilesOnly : public Assimp::DefaultIOSystem {
 public:
  // DefaultIOSystem::Exists fopen()s the file, which blocks on a FIFO as well.
  bool Exists(const char* file) const override {
    return file && core::is_readable_regular_file(file).ok;
  }
  Assimp::IOStream* Open(const char* file, const char* mode = "rb") override {
    if (!file || !core::is_readable_regular_file(file).ok) return nullptr;
    return Assimp::DefaultIOSystem::Open(file, mode);
  }
};

}  // namespace

MeshData import_mesh_in_process(const std::filesystem::path& path) {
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

namespace {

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

MeshReplyHeader reply_header(std::uint32_t kind, std::uint64_t a, std::uint64_t b) {
  MeshReplyHeader h{};
  std::memcpy(h.magic, kMeshReplyMagic, sizeof h.magic);
  h.kind = kind;
  h.count_a = a;
  h.count_b = b;
  return h;
}

}  // namespace

bool write_mesh_reply(int fd, const MeshData& m) {
  const MeshReplyHeader h = reply_header(kMeshReplyMesh, m.vertices.size(), m.triangles.size());
  bool ok = write_all(fd, &h, sizeof h);
  for (const Eigen::Vector3d& v : m.vertices)
    ok = ok && write_all(fd, v.data(), 3 * sizeof(double));
  return ok && write_all(fd, m.triangles.data(), m.triangles.size() * sizeof(m.triangles[0]));
}

bool write_mesh_error_reply(int fd, const std::string& message) {
  const std::size_t n = std::min(message.size(), kMaxMeshReplyMessageBytes);
  const MeshReplyHeader h = reply_header(kMeshReplyError, n, 0);
  return write_all(fd, &h, sizeof h) && write_all(fd, message.data(), n);
}

}  // namespace ofn::scenes
