#pragma once
// Helpers shared by the mesh readers and writers (fe/mesh_io_msh.cpp, mesh_io_inp.cpp,
// mesh_io.cpp). Internal to cosim_fe: not part of the fe/mesh_io.hpp interface.
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

#include "fe/error.hpp"
#include "fe/mesh.hpp"

namespace cosim::fe::detail {

std::string upper(std::string_view text);
std::string_view trim(std::string_view text);
// Whole-token numbers; std::from_chars is locale independent and allocation free.
// A leading '+' (allowed by Abaqus and printf) is accepted.
bool parse_integer(std::string_view token, std::int64_t& value);
bool parse_real(std::string_view token, double& value);
double element_volume(ElementType type, const std::vector<double>& x, const std::vector<double>& y,
                      const std::vector<double>& z, const Index* nodes);
void sort_unique(std::vector<Index>& values);
// Drops nodes that no element references (they would carry no mass in the explicit
// solver) and renumbers the rest in their original order; node sets follow.
void drop_unreferenced_nodes(Mesh& mesh);
std::ifstream open_for_reading(const std::string& path);
// Shortest round-trip text of a double.
std::string format_real(double value);

// Writes through `path + ".tmp"` and renames on success, so readers never see a
// half-written file; the temporary is removed when anything fails.
template <class WriteBody>
void write_atomically(const std::string& path, WriteBody&& body) {
  const std::string temporary = path + ".tmp";
  try {
    {
      std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
      if (!out) throw Error(temporary + ": cannot open for writing: " + std::strerror(errno));
      body(out);
      out.flush();
      if (!out) throw Error(temporary + ": write failed: " + std::strerror(errno));
    }
    std::error_code ec;
    std::filesystem::rename(temporary, path, ec);
    if (ec) throw Error(path + ": cannot rename " + temporary + ": " + ec.message());
  } catch (...) {
    std::error_code ignored;
    std::filesystem::remove(temporary, ignored);
    throw;
  }
}

}  // namespace cosim::fe::detail
