// The mesh importer program (ofnsim-mesh-import) that load_mesh_file starts: its import equals
// the in-process one byte for byte, and a missing helper, a helper that crashes, is killed,
// hangs, fails, or writes garbage or too much is an error naming the mesh file, never a crash
// or a hang of this process. Fake helpers are shell scripts named by OFN_MESH_IMPORTER.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <thread>

#include "core/config.h"
#include "core/interrupt.h"
#include "scenes/mesh_import.h"
#include "scenes/scene.h"
#include "tests/test_tmp.h"

namespace {

namespace fs = std::filesystem;
using ofn::scenes::MeshData;

// Sets OFN_MESH_IMPORTER for one test and restores what it was.
class ImporterOverride {
 public:
  explicit ImporterOverride(const std::string& value) {
    if (const char* v = std::getenv(ofn::scenes::kMeshImporterEnv)) saved_ = v;
    ::setenv(ofn::scenes::kMeshImporterEnv, value.c_str(), 1);
  }
  ~ImporterOverride() {
    if (saved_)
      ::setenv(ofn::scenes::kMeshImporterEnv, saved_->c_str(), 1);
    else
      ::unsetenv(ofn::scenes::kMeshImporterEnv);
  }
  ImporterOverride(const ImporterOverride&) = delete;
  ImporterOverride& operator=(const ImporterOverride&) = delete;

 private:
  std::optional<std::string> saved_;
};

fs::path importer_dir() {
  static const fs::path d = ofn::test::fresh_tmp_dir("mesh_importer");
  return d;
}

fs::path one_triangle_obj() {
  const fs::path p = importer_dir() / "tri.obj";
  std::ofstream(p) << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  return p;
}

// A fake helper: a shell script with `body`.
fs::path fake_importer(const std::string& name, const std::string& body) {
  const fs::path p = importer_dir() / name;
  std::ofstream(p) << "#!/bin/sh\n" << body << "\n";
  ::chmod(p.c_str(), 0755);
  return p;
}

// The ConfigError text of loading `mesh` with the helper `importer`.
std::string error_with(const fs::path& importer, const fs::path& mesh) {
  const ImporterOverride o(importer.string());
  try {
    ofn::scenes::load_mesh_file(mesh, {"scene.yaml", 3, 5}, "objects.0.file");
  } catch (const ofn::core::ConfigError& e) {
    return e.what();
  }
  ADD_FAILURE() << "loaded " << mesh << " with " << importer;
  return "";
}

void expect_named_error(const std::string& e, const std::string& what) {
  EXPECT_NE(e.find("scene.yaml:3:5"), std::string::npos) << e;
  EXPECT_NE(e.find("cannot read mesh file " + one_triangle_obj().string()), std::string::npos) << e;
  EXPECT_NE(e.find(what), std::string::npos) << e;
}

bool same_bytes(const MeshData& a, const MeshData& b) {
  return a.vertices.size() == b.vertices.size() && a.triangles.size() == b.triangles.size() &&
         std::memcmp(a.vertices.data(), b.vertices.data(),
                     a.vertices.size() * sizeof(a.vertices[0])) == 0 &&
         std::memcmp(a.triangles.data(), b.triangles.data(),
                     a.triangles.size() * sizeof(a.triangles[0])) == 0;
}

const std::string kRealImporter = std::string(OFN_BINARY_DIR) + "/ofnsim-mesh-import";

}  // namespace

TEST(MeshImporter, HelperImportIsTheInProcessImportByteForByte) {
  const ImporterOverride o(kRealImporter);
  // The village's house (what the shipped scenes load), and an OBJ with a zero-area triangle
  // (dropped) and two meshes.
  const fs::path two = importer_dir() / "two.obj";
  std::ofstream(two) << "o a\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 2 0 0\nf 1 2 3\nf 1 2 4\n"
                     << "o b\nv 0 0 1.1\nv 1 0 1\nv 0 1 1.3e-7\nf 5 6 7\n";
  for (const fs::path& p :
       {fs::path(OFN_SOURCE_DIR) / "scenes/meshes/gable_house.obj", two, one_triangle_obj()}) {
    const MeshData via_helper = ofn::scenes::load_mesh_file(p, {}, "file");
    const MeshData in_process = ofn::scenes::import_mesh_in_process(p);
    EXPECT_GT(via_helper.triangles.size(), 0u) << p;
    EXPECT_TRUE(same_bytes(via_helper, in_process)) << p;
  }
}

TEST(MeshImporter, MissingHelperIsANamedError) {
  const std::string e = error_with(importer_dir() / "no-such-importer", one_triangle_obj());
  expect_named_error(e, "the mesh importer OFN_MESH_IMPORTER=");
  EXPECT_NE(e.find("no-such-importer is not an executable file"), std::string::npos) << e;
  // A file that is not executable, and a folder, are not one either.
  const fs::path plain = importer_dir() / "not-executable";
  std::ofstream(plain) << "#!/bin/sh\n";
  expect_named_error(error_with(plain, one_triangle_obj()), "is not an executable file");
  expect_named_error(error_with(importer_dir(), one_triangle_obj()), "is not an executable file");
}

TEST(MeshImporter, CrashedOrKilledHelperIsANamedError) {
  expect_named_error(error_with(fake_importer("segv", "kill -SEGV $$"), one_triangle_obj()),
                     "the mesh reader (assimp) crashed on it (signal 11");
  expect_named_error(error_with(fake_importer("killed", "kill -KILL $$"), one_triangle_obj()),
                     "crashed on it (signal 9");
  expect_named_error(error_with(fake_importer("xcpu", "kill -XCPU $$"), one_triangle_obj()),
                     "s of CPU time");
  expect_named_error(error_with(fake_importer("exit5", "exit 5"), one_triangle_obj()),
                     "the mesh reader (assimp) failed (exit status 5)");
  // Killed half-way through a reply it had started.
  expect_named_error(
      error_with(fake_importer("half", "printf 'OFNMESH1\\000\\000\\000'; kill -KILL $$"),
                 one_triangle_obj()),
      "crashed on it (signal 9");
}

TEST(MeshImporter, GarbageOrTooMuchFromTheHelperIsANamedError) {
  const auto& tri = one_triangle_obj();
  expect_named_error(error_with(fake_importer("text", "printf 'hello, parent'"), tri),
                     "garbled reply from the mesh reader (no complete reply header)");
  expect_named_error(error_with(fake_importer("nothing", "exit 0"), tri),
                     "garbled reply from the mesh reader (no complete reply header)");
  expect_named_error(error_with(fake_importer("zeros", "exec head -c 100000000 /dev/zero"), tri),
                     "garbled reply from the mesh reader (not a reply header)");
  // The header alone is checked before anything is allocated: 2^64 - 1 vertices.
  const std::string magic = "OFNMESH1\\000\\000\\000\\000\\000\\000\\000\\000";
  expect_named_error(
      error_with(fake_importer("huge", "printf '" + magic +
                                           "\\377\\377\\377\\377\\377\\377\\377\\377"
                                           "\\001\\000\\000\\000\\000\\000\\000\\000'"),
                 tri),
      "garbled reply from the mesh reader (a header declaring 18446744073709551615 vertices");
  // One vertex (three zero doubles) and a triangle indexing vertex 7.
  std::string zeros;
  for (int i = 0; i < 24; ++i) zeros += "\\000";
  expect_named_error(
      error_with(fake_importer("badindex", "printf '" + magic +
                                               "\\001\\000\\000\\000\\000\\000\\000\\000"
                                               "\\001\\000\\000\\000\\000\\000\\000\\000" +
                                               zeros +
                                               "\\000\\000\\000\\000\\000\\000\\000\\000"
                                               "\\007\\000\\000\\000'"),
                 tri),
      "garbled reply from the mesh reader (a vertex index out of range)");
  // A correct reply, then more: one byte, and an endless stream.
  expect_named_error(
      error_with(fake_importer("more", "'" + kRealImporter + "' \"$@\"; printf x"), tri),
      "garbled reply from the mesh reader (more bytes than its header declares)");
  expect_named_error(
      error_with(fake_importer("flood", "'" + kRealImporter + "' \"$@\"; exec cat /dev/zero"), tri),
      "garbled reply from the mesh reader (more bytes than its header declares)");
  // A short reply: the header declares more than comes.
  expect_named_error(error_with(fake_importer("short", "printf '" + magic +
                                                           "\\001\\000\\000\\000\\000\\000\\000"
                                                           "\\000\\001\\000\\000\\000\\000\\000"
                                                           "\\000\\000\\000'"),
                                tri),
                     "garbled reply from the mesh reader (a reply shorter than its header");
}

TEST(MeshImporter, AnInterruptStopsAHangingHelper) {
  const fs::path hang = fake_importer("hang", "exec sleep 60");
  const ImporterOverride o(hang.string());
  const auto t0 = std::chrono::steady_clock::now();
  std::thread interrupter([] {
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    ofn::core::interrupt_flag().store(1);
  });
  EXPECT_THROW(ofn::scenes::load_mesh_file(one_triangle_obj(), {"scene.yaml", 3, 5}, "file"),
               ofn::core::Interrupted);
  interrupter.join();
  ofn::core::interrupt_flag().store(0);
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(10));
  // The next load works again.
  const ImporterOverride real(kRealImporter);
  EXPECT_EQ(ofn::scenes::load_mesh_file(one_triangle_obj(), {}, "file").triangles.size(), 1u);
}
