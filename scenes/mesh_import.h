// The assimp import of a mesh file and the reply of the helper program that runs it
// (ofnsim-mesh-import, scenes/mesh_import/main.cpp). load_mesh_file (scene.h) starts that
// program through core::start_process and reads its reply; the program, the fuzz target's
// in-process fallback and the tests call import_mesh_in_process.
//
// The reply, written to the helper's standard output (native byte order: the same machine):
//   header, 32 bytes: magic "OFNMESH1" (8), kind (u32: 0 mesh, 1 error), reserved (u32, 0),
//                     count_a (u64), count_b (u64)
//   kind 0 (mesh):    count_a vertices, count_b triangles; then count_a * 3 doubles (x, y, z)
//                     and count_b * 3 u32 vertex indices
//   kind 1 (error):   count_a bytes of message (the whole error text, naming the file),
//                     count_b = 0
// The reader (load_mesh_file) trusts nothing of it: the header is checked against
// kMaxSceneTriangles, the importer's memory budget and kMaxMeshReplyMessageBytes before
// anything is allocated, every index against the vertex count, every vertex for finiteness,
// and a byte beyond the declared size is an error.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>

#include "scenes/scene.h"

namespace ofn::scenes {

/// Why a mesh import failed; what() is the whole message, naming the file.
class MeshReadError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The assimp import of `path` in this process, with no resource limits (the header checks of
/// load_mesh_file are not repeated here). Throws MeshReadError.
MeshData import_mesh_in_process(const std::filesystem::path& path);

inline constexpr char kMeshReplyMagic[8] = {'O', 'F', 'N', 'M', 'E', 'S', 'H', '1'};
inline constexpr std::uint32_t kMeshReplyMesh = 0;
inline constexpr std::uint32_t kMeshReplyError = 1;
inline constexpr std::size_t kMaxMeshReplyMessageBytes = 64 * 1024;

struct MeshReplyHeader {
  char magic[8];
  std::uint32_t kind;
  std::uint32_t reserved;
  std::uint64_t count_a;
  std::uint64_t count_b;
};
static_assert(sizeof(MeshReplyHeader) == 32);

/// Writes a mesh reply to `fd`; false on a write error.
bool write_mesh_reply(int fd, const MeshData& m);
/// Writes an error reply (the message cut to kMaxMeshReplyMessageBytes); false on a write error.
bool write_mesh_error_reply(int fd, const std::string& message);

/// The helper's file name, and the environment variable that overrides where it is.
inline constexpr const char* kMeshImporterName = "ofnsim-mesh-import";
inline constexpr const char* kMeshImporterEnv = "OFN_MESH_IMPORTER";

}  // namespace ofn::scenes
