#include "src/model/rigid_shapes.hpp"

#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

#include "rigid/error.hpp"
#include "src/common/text.hpp"
#include "src/model/model_error.hpp"
#include "src/model/placement.hpp"

namespace cosim::app {
namespace {

namespace fs = std::filesystem;

// A closed triangle surface from Wavefront OBJ ("v x y z", "f i j k ..." with 1-based
// or negative indices, "i/t/n" forms, polygons fanned) or STL (binary: 84-byte header
// + 50 bytes per triangle; else ASCII "vertex x y z" triples). STL triangles keep
// their own vertices (the distance and winding-number queries do not need shared ones).
rigid::TriangleMesh read_surface(const std::string& path, const std::string& k) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw SceneRuntimeError(k, "cannot open surface mesh " + path);
  std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  rigid::TriangleMesh mesh;
  const std::string ext = to_lower(fs::path(path).extension().string());
  if (ext == ".obj") {
    std::istringstream lines(data);
    std::string line;
    int number = 0;
    while (std::getline(lines, line)) {
      ++number;
      std::istringstream ls(line);
      std::string tag;
      ls >> tag;
      if (tag == "v") {
        double x = 0, y = 0, z = 0;
        if (!(ls >> x >> y >> z))
          throw SceneRuntimeError(k, path + ":" + std::to_string(number) + ": bad vertex");
        mesh.vertices.emplace_back(x, y, z);
      } else if (tag == "f") {
        std::vector<int> face;
        std::string item;
        while (ls >> item) {
          int i = 0;
          try {
            i = std::stoi(item.substr(0, item.find('/')));
          } catch (const std::exception&) {
            throw SceneRuntimeError(k, path + ":" + std::to_string(number) + ": bad face index \"" + item + "\"");
          }
          face.push_back(i < 0 ? static_cast<int>(mesh.vertices.size()) + i : i - 1);
        }
        if (face.size() < 3) throw SceneRuntimeError(k, path + ":" + std::to_string(number) + ": face with < 3 vertices");
        for (std::size_t j = 1; j + 1 < face.size(); ++j) mesh.triangles.push_back({face[0], face[j], face[j + 1]});
      }
    }
  } else {
    std::uint32_t n = 0;
    if (data.size() >= 84) std::memcpy(&n, data.data() + 80, 4);
    if (data.size() >= 84 && data.size() == 84 + 50 * static_cast<std::size_t>(n)) {
      for (std::uint32_t t = 0; t < n; ++t) {
        const char* p = data.data() + 84 + 50 * static_cast<std::size_t>(t) + 12;
        for (int v = 0; v < 3; ++v) {
          float c[3];
          std::memcpy(c, p + 12 * v, 12);
          mesh.vertices.emplace_back(c[0], c[1], c[2]);
        }
        const int b = static_cast<int>(3 * t);
        mesh.triangles.push_back({b, b + 1, b + 2});
      }
    } else {
      std::istringstream words(data);
      std::string w;
      while (words >> w) {
        if (w != "vertex") continue;
        double x = 0, y = 0, z = 0;
        if (!(words >> x >> y >> z)) throw SceneRuntimeError(k, path + ": bad ASCII STL vertex");
        mesh.vertices.emplace_back(x, y, z);
        if (mesh.vertices.size() % 3 == 0) {
          const int b = static_cast<int>(mesh.vertices.size()) - 3;
          mesh.triangles.push_back({b, b + 1, b + 2});
        }
      }
    }
  }
  if (mesh.triangles.empty()) throw SceneRuntimeError(k, path + ": no triangles");
  try {
    rigid::validate(rigid::Shape{mesh});
  } catch (const rigid::InvalidParameter& e) {
    throw SceneRuntimeError(k, path + ": " + e.what());
  }
  return mesh;
}

}  // namespace

rigid::Shape make_rigid_shape(const RigidShapeSpec& s, const std::string& k) {
  switch (s.kind) {
    case RigidShapeSpec::Kind::Box: return rigid::Box{to_vector(s.half_extents_m)};
    case RigidShapeSpec::Kind::Cylinder: return rigid::Cylinder{s.radius_m, s.half_height_m};
    case RigidShapeSpec::Kind::Plane: return rigid::Plane{};
    case RigidShapeSpec::Kind::Ellipsoid: return rigid::Ellipsoid{to_vector(s.semi_axes_m)};
    case RigidShapeSpec::Kind::Mesh: break;
  }
  return read_surface(s.mesh_file, k + ".shape.mesh.file");
}


}  // namespace cosim::app
