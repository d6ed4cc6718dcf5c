#include "rigid/surface_mesh_io.hpp"

#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <vector>

namespace cosim::rigid {

namespace {

bool parse_double(const std::string& token, double& value) {
  const char* begin = token.data() + (!token.empty() && token.front() == '+' ? 1 : 0);
  const auto [end, ec] = std::from_chars(begin, token.data() + token.size(), value);
  return ec == std::errc() && end == token.data() + token.size() && std::isfinite(value);
}

bool parse_int(const std::string& token, long long& value) {
  if (token.empty()) return false;
  const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
  return ec == std::errc() && end == token.data() + token.size();
}

std::string read_all(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw SurfaceMeshError(path, 0, "cannot open");
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

TriangleMesh validated(TriangleMesh mesh, const std::string& name) {
  if (mesh.triangles.empty()) throw SurfaceMeshError(name, 0, "no triangles");
  try {
    validate(Shape{mesh});
  } catch (const InvalidParameter& e) {
    throw SurfaceMeshError(name, 0, e.what());
  }
  return mesh;
}

}  // namespace

TriangleMesh read_obj(std::istream& in, const std::string& name) {
  TriangleMesh mesh;
  struct PendingFace {
    std::vector<long long> indices;  // as written (1-based or negative)
    int line;
    std::size_t vertices_before;  // for negative (relative) indices
  };
  std::vector<PendingFace> faces;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    std::istringstream ls(line);
    std::string tag;
    if (!(ls >> tag) || tag[0] == '#') continue;
    if (tag == "v") {
      double c[3];
      std::string token;
      for (double& v : c)
        if (!(ls >> token) || !parse_double(token, v))
          throw SurfaceMeshError(name, number, "vertex needs three finite coordinates");
      mesh.vertices.emplace_back(c[0], c[1], c[2]);
    } else if (tag == "f") {
      PendingFace f{{}, number, mesh.vertices.size()};
      std::string item;
      while (ls >> item) {
        long long i = 0;
        if (!parse_int(item.substr(0, item.find('/')), i) || i == 0)
          throw SurfaceMeshError(name, number, "bad face index \"" + item + "\"");
        f.indices.push_back(i);
      }
      if (f.indices.size() < 3) throw SurfaceMeshError(name, number, "face with fewer than 3 vertices");
      faces.push_back(std::move(f));
    }
  }
  const long long n = static_cast<long long>(mesh.vertices.size());
  for (const PendingFace& f : faces) {
    std::vector<int> v;
    for (long long i : f.indices) {
      const long long k = i < 0 ? static_cast<long long>(f.vertices_before) + i : i - 1;
      if (k < 0 || k >= n)
        throw SurfaceMeshError(
            name, f.line,
            "face index " + std::to_string(i) + " refers to no vertex (" + std::to_string(n) + " vertices)");
      v.push_back(static_cast<int>(k));
    }
    for (std::size_t j = 1; j + 1 < v.size(); ++j) mesh.triangles.push_back({v[0], v[j], v[j + 1]});
  }
  return validated(std::move(mesh), name);
}

TriangleMesh read_obj(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw SurfaceMeshError(path, 0, "cannot open");
  return read_obj(in, path);
}

TriangleMesh read_stl_data(const std::string& data, const std::string& name) {
  TriangleMesh mesh;
  std::uint32_t count = 0;
  if (data.size() >= 84) std::memcpy(&count, data.data() + 80, 4);
  const bool binary = data.size() >= 84 && data.size() == 84 + 50 * static_cast<std::size_t>(count);
  if (binary) {
    for (std::uint32_t t = 0; t < count; ++t) {
      const char* p = data.data() + 84 + 50 * static_cast<std::size_t>(t) + 12;  // skip the normal
      for (int v = 0; v < 3; ++v) {
        float c[3];
        std::memcpy(c, p + 12 * v, 12);
        if (!std::isfinite(c[0]) || !std::isfinite(c[1]) || !std::isfinite(c[2]))
          throw SurfaceMeshError(name, 0, "triangle " + std::to_string(t) + " has a non-finite vertex");
        mesh.vertices.emplace_back(c[0], c[1], c[2]);
      }
      const int b = static_cast<int>(3 * t);
      mesh.triangles.push_back({b, b + 1, b + 2});
    }
    return validated(std::move(mesh), name);
  }
  if (data.rfind("solid", 0) != 0) {
    const std::string expected =
        data.size() >= 84 ? std::to_string(84 + 50 * static_cast<std::size_t>(count)) : "at least 84";
    throw SurfaceMeshError(name, 0,
                           "neither ASCII STL (no leading \"solid\") nor binary STL (" + std::to_string(data.size()) +
                               " bytes, expected " + expected + ")");
  }
  // ASCII: a small state machine over the records, with line numbers.
  std::istringstream in(data);
  std::string line;
  int number = 0, vertices_in_loop = 0;
  enum class State { Solid, Facet, Loop, EndLoop, Done } state = State::Solid;
  while (std::getline(in, line)) {
    ++number;
    std::istringstream ls(line);
    std::string word;
    if (!(ls >> word)) continue;
    auto fail = [&](const std::string& what) { throw SurfaceMeshError(name, number, what); };
    if (number == 1 && word == "solid") continue;
    if (word == "facet") {
      if (state != State::Solid) fail("\"facet\" inside another facet");
      state = State::Facet;
    } else if (word == "outer") {
      if (state != State::Facet) fail("\"outer loop\" outside a facet");
      state = State::Loop;
      vertices_in_loop = 0;
    } else if (word == "vertex") {
      if (state != State::Loop) fail("\"vertex\" outside an outer loop");
      double c[3];
      std::string token;
      for (double& v : c)
        if (!(ls >> token) || !parse_double(token, v)) fail("vertex needs three finite coordinates");
      if (++vertices_in_loop > 3) fail("more than 3 vertices in a facet");
      mesh.vertices.emplace_back(c[0], c[1], c[2]);
    } else if (word == "endloop") {
      if (state != State::Loop || vertices_in_loop != 3) fail("a facet needs exactly 3 vertices");
      const int b = static_cast<int>(mesh.vertices.size()) - 3;
      mesh.triangles.push_back({b, b + 1, b + 2});
      state = State::EndLoop;
    } else if (word == "endfacet") {
      if (state != State::EndLoop) fail("\"endfacet\" without a completed loop");
      state = State::Solid;
    } else if (word == "endsolid") {
      if (state != State::Solid) fail("\"endsolid\" inside a facet");
      state = State::Done;
    } else {
      fail("unknown ASCII STL record \"" + word + "\"");
    }
  }
  if (state != State::Done) throw SurfaceMeshError(name, number, "ASCII STL ends without \"endsolid\"");
  return validated(std::move(mesh), name);
}

TriangleMesh read_stl(const std::string& path) { return read_stl_data(read_all(path), path); }

TriangleMesh read_surface_mesh(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (ext == ".obj") return read_obj(path);
  if (ext == ".stl") return read_stl(path);
  throw SurfaceMeshError(path, 0, "unsupported extension (expected .obj or .stl)");
}

}  // namespace cosim::rigid
