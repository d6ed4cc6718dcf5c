#include "fe/mesh_io_detail.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>

#include "fe/geometry.hpp"

namespace cosim::fe::detail {

std::string upper(std::string_view text) {
  std::string out(text);
  for (char& c : out) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return out;
}

std::string_view trim(std::string_view text) {
  const auto is_space = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; };
  while (!text.empty() && is_space(text.front())) text.remove_prefix(1);
  while (!text.empty() && is_space(text.back())) text.remove_suffix(1);
  return text;
}

// Whole-token numbers; std::from_chars is locale independent and allocation free.
// A leading '+' (allowed by Abaqus and printf) is not accepted by from_chars itself.
bool parse_integer(std::string_view token, std::int64_t& value) {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  if (token.empty()) return false;
  const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
  return ec == std::errc() && end == token.data() + token.size();
}

bool parse_real(std::string_view token, double& value) {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  if (token.empty()) return false;
  const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
  return ec == std::errc() && end == token.data() + token.size() && std::isfinite(value);
}

double element_volume(ElementType type, const std::vector<double>& x, const std::vector<double>& y,
                      const std::vector<double>& z, const Index* nodes) {
  double p[8][3];
  const int npe = nodes_per_element(type);
  for (int a = 0; a < npe; ++a) {
    p[a][0] = x[nodes[a]];
    p[a][1] = y[nodes[a]];
    p[a][2] = z[nodes[a]];
  }
  if (type == ElementType::Hex8) return hex8_volume(p);
  double q[4][3];
  for (int a = 0; a < 4; ++a)
    for (int c = 0; c < 3; ++c) q[a][c] = p[a][c];
  return tet4_volume(q);
}

void sort_unique(std::vector<Index>& values) {
  std::sort(values.begin(), values.end());
  values.erase(std::unique(values.begin(), values.end()), values.end());
}

// Drops nodes that no element references (they would carry no mass in the explicit
// solver) and renumbers the rest in their original order; node sets follow.
void drop_unreferenced_nodes(Mesh& mesh) {
  std::vector<Index> new_index(mesh.x.size(), -1);
  for (const auto& block : mesh.blocks)
    for (Index n : block.connectivity) new_index[n] = 0;
  Index next = 0;
  for (auto& slot : new_index)
    if (slot == 0) slot = next++;
  if (next == mesh.num_nodes()) return;
  std::vector<double> x(next), y(next), z(next);
  for (std::size_t i = 0; i < new_index.size(); ++i)
    if (new_index[i] >= 0) {
      x[new_index[i]] = mesh.x[i];
      y[new_index[i]] = mesh.y[i];
      z[new_index[i]] = mesh.z[i];
    }
  mesh.x = std::move(x);
  mesh.y = std::move(y);
  mesh.z = std::move(z);
  for (auto& block : mesh.blocks)
    for (Index& n : block.connectivity) n = new_index[n];
  for (auto& [name, nodes] : mesh.node_sets) {
    std::vector<Index> kept;
    kept.reserve(nodes.size());
    for (Index n : nodes)
      if (new_index[n] >= 0) kept.push_back(new_index[n]);
    nodes = std::move(kept);
  }
}

std::ifstream open_for_reading(const std::string& path) {
  std::error_code ec;  // an ifstream opens a directory and reads it as an empty file
  if (std::filesystem::is_directory(path, ec)) throw MeshFileError(path, 0, "is a directory, not a mesh file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw MeshFileError(path, 0, std::string("cannot open: ") + std::strerror(errno));
  return in;
}

std::string format_real(double value) {
  char buffer[32];
  const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, value);
  (void)ec;  // 32 chars always hold the shortest round-trip form of a double
  return std::string(buffer, end);
}
}  // namespace cosim::fe::detail
