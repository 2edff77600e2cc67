// Tests of loadMesh (geometry/mesh_loader.hpp).

#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include "rearrange/core/error.hpp"
#include "rearrange/geometry/mesh_loader.hpp"

namespace rearrange::geometry {
namespace {

namespace fs = std::filesystem;

/// A temporary directory removed at the end of the test.
class MeshFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("rearrange_mesh_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
            "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string write(const std::string& name, const std::string& text) {
    const fs::path path = dir_ / name;
    std::ofstream(path) << text;
    return path.string();
  }
  fs::path dir_;
};

// A cube with corners at +-1, six quad faces.
const char* kCubeObj =
    "v -1 -1 -1\nv 1 -1 -1\nv 1 1 -1\nv -1 1 -1\nv -1 -1 1\nv 1 -1 1\nv 1 1 1\nv -1 1 1\n"
    "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n";

TEST_F(MeshFiles, LoadsAnObjTriangulatedAndScaled) {
  const std::string path = write("cube.obj", kCubeObj);
  const auto mesh = loadMesh(path, Eigen::Vector3d(0.5, 1.0, 2.0));
  ASSERT_TRUE(mesh);
  EXPECT_EQ(mesh->triangles.size(), 12u);
  EXPECT_EQ(mesh->source, path);
  const Aabb box = computeAabb(Shape::fromMesh(mesh), Eigen::Isometry3d::Identity());
  EXPECT_TRUE(box.min.isApprox(Eigen::Vector3d(-0.5, -1.0, -2.0)));
  EXPECT_TRUE(box.max.isApprox(Eigen::Vector3d(0.5, 1.0, 2.0)));
  for (const Eigen::Vector3i& t : mesh->triangles)
    EXPECT_TRUE((t.array() >= 0).all() && (t.array() < int(mesh->vertices.size())).all());
}

// A file the mesh names is checked like the mesh: an OBJ whose mtllib is a FIFO loads without its
// materials instead of blocking on the FIFO. (A helper thread plays the FIFO's writer if the
// loader ever waits on it, so a regression fails here instead of hanging.)
TEST_F(MeshFiles, AFileTheMeshNamesIsNeverOpenedIfItIsAFifo) {
  const std::string fifo = (dir_ / "materials.mtl").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const std::string path = write("cube.obj", std::string("mtllib materials.mtl\n") + kCubeObj);
  std::atomic<bool> done{false}, waitedOn{false};
  std::thread writer([&] {
    while (!done) {
      const int fd = ::open(fifo.c_str(), O_WRONLY | O_NONBLOCK);  // succeeds iff a reader waits
      if (fd >= 0) {
        waitedOn = true;
        ::close(fd);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  });
  std::shared_ptr<const TriangleMesh> mesh;
  EXPECT_NO_THROW(mesh = loadMesh(path));
  done = true;
  writer.join();
  EXPECT_FALSE(waitedOn) << "the loader opened the FIFO";
  ASSERT_TRUE(mesh);
  EXPECT_EQ(mesh->triangles.size(), 12u);
}

TEST_F(MeshFiles, LoadsAnAsciiStl) {
  const std::string path =
      write("tri.stl",
            "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n"
            "vertex 0 1 0\nendloop\nendfacet\nendsolid t\n");
  const auto mesh = loadMesh(path);
  EXPECT_EQ(mesh->triangles.size(), 1u);
  EXPECT_EQ(mesh->vertices.size(), 3u);
  // Lines may end in CR alone (the solid's name was skipped to the end of the file).
  const std::string cr =
      write("cr.stl",
            "solid t\rfacet normal 0 0 1\router loop\rvertex 0 0 0\rvertex 1 0 0\r"
            "vertex 0 1 0\rendloop\rendfacet\rendsolid t\r");
  EXPECT_EQ(loadMesh(cr)->triangles.size(), 1u);
}

// The vertex check takes what OBJ writers write: a position, with w or a colour after it.
TEST_F(MeshFiles, LoadsAnObjWithVertexWeightsAndColours) {
  const std::string path = write("tet.obj",
                                 "v -0.02 -0.02 0 1.0\nv 0.02 -0.02 0 1\nv 0 +2e-2 0 1\n"
                                 "v 0 0 0.03 1\nf 1 2 3\nf 1 2 4\nf 2 3 4\nf 1 3 4\n");
  EXPECT_EQ(loadMesh(path)->triangles.size(), 4u);
  const std::string coloured =
      write("coloured.obj",
            "v -0.02 -0.02 0 1 0 0\nv 0.02 -0.02 0 0 1 0\nv 0 0.02 0 0 0 1\nv 0 0 0.03 1 1 1\n"
            "f 1 2 3\nf 1 2 4\nf 2 3 4\nf 1 3 4\n");
  const auto mesh = loadMesh(coloured);
  EXPECT_EQ(mesh->triangles.size(), 4u);
  EXPECT_EQ(mesh->vertices.size(), 4u);
}

// The COLLADA check of counts, strides and offsets passes a file whose numbers fit its data,
// offsets and several params included.
TEST_F(MeshFiles, LoadsACollada) {
  const std::string path = write(
      "tet.dae",
      "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n<COLLADA "
      "xmlns=\"http://www.collada.org/2005/11/COLLADASchema\" version=\"1.4.1\">\n"
      "<asset><unit meter=\"1\"/><up_axis>Z_UP</up_axis></asset><library_geometries>\n"
      "<geometry id=\"g\"><mesh><source id=\"pos\"><float_array id=\"pos-a\" count=\"13\">9 "
      "-0.02 -0.02 0  0.02 -0.02 0  0 0.02 0  0 0 0.03</float_array><technique_common><accessor "
      "source=\"#pos-a\" count=\"4\" stride=\"3\" offset=\"1\"><param name=\"X\" type=\"float\"/>"
      "<param name=\"Y\" type=\"float\"/><param name=\"Z\" type=\"float\"/></accessor>"
      "</technique_common></source><vertices id=\"v\"><input semantic=\"POSITION\" "
      "source=\"#pos\"/></vertices><triangles count=\"4\"><input semantic=\"VERTEX\" "
      "source=\"#v\" offset=\"0\"/><p>0 1 2 0 1 3 1 2 3 0 2 3</p></triangles></mesh></geometry>"
      "</library_geometries><library_visual_scenes><visual_scene id=\"s\"><node "
      "id=\"n\"><instance_geometry url=\"#g\"/></node></visual_scene></library_visual_scenes>"
      "<scene><instance_visual_scene url=\"#s\"/></scene></COLLADA>\n");
  const auto mesh = loadMesh(path);
  EXPECT_EQ(mesh->triangles.size(), 4u);
  EXPECT_EQ(mesh->vertices.size(), 4u);
}

TEST_F(MeshFiles, SamePathAndScaleShareOneMesh) {
  const std::string path = write("cube.obj", kCubeObj);
  EXPECT_EQ(loadMesh(path), loadMesh(path));
  EXPECT_NE(loadMesh(path), loadMesh(path, Eigen::Vector3d::Constant(0.001)));
}

TEST_F(MeshFiles, MissingOrBrokenFilesRaiseMissingMeshNamingTheFile) {
  const std::string missing = (dir_ / "nope.stl").string();
  try {
    loadMesh(missing);
    FAIL() << "a missing mesh loaded";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::MissingMesh);
    EXPECT_EQ(e.source(), missing);
  }
  const std::string garbage = write("garbage.stl", "this is not a mesh\x01\x02");
  try {
    loadMesh(garbage);
    FAIL() << "a garbage mesh loaded";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::MissingMesh);
    EXPECT_EQ(e.source(), garbage);
  }
  EXPECT_THROW(loadMesh(write("cube.obj", kCubeObj), Eigen::Vector3d(1, 0, 1)), Error);
}

}  // namespace
}  // namespace rearrange::geometry
