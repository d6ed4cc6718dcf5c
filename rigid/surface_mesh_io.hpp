#pragma once
// Surface meshes of rigid shapes (rigid::TriangleMesh) from Wavefront OBJ and STL.
//   OBJ: "v x y z [w]" vertices; "f a b c ..." faces with 1-based or negative
//        (relative) indices in the "i", "i/t", "i//n", "i/t/n" forms, polygons fanned
//        from their first vertex; other records (vt, vn, g, o, s, usemtl, mtllib, #)
//        are skipped. Every index is checked against the vertex count.
//   STL: binary (80-byte header, uint32 count, 50 bytes per triangle: the file size
//        must be 84 + 50 count) or ASCII ("solid", then "facet normal" / "outer loop" /
//        three "vertex x y z" / "endloop" / "endfacet", "endsolid"). Triangles keep
//        their own vertices (the distance and winding-number queries need no shared
//        ones); the stored facet normals are not used.
// The result is checked with rigid::validate. Errors are SurfaceMeshError naming the
// file and, for text formats, the 1-based line.
#include <istream>
#include <string>

#include "rigid/error.hpp"
#include "rigid/shapes.hpp"

namespace cosim::rigid {

// "FILE:LINE: reason" (":LINE" only when line > 0), built with append(): GCC 12 warns
// falsely (-Wrestrict) on ":" + std::to_string(...).
inline std::string located(const std::string& file, int line, const std::string& reason) {
  std::string s = file;
  if (line > 0) s.append(":").append(std::to_string(line));
  return s.append(": ").append(reason);
}

class SurfaceMeshError : public Error {
 public:
  SurfaceMeshError(std::string file, int line, const std::string& reason)
      : Error(located(file, line, reason)),
        file_(std::move(file)),
        line_(line) {}
  const std::string& file() const { return file_; }
  int line() const { return line_; }  // 0 when not tied to a line

 private:
  std::string file_;
  int line_;
};

TriangleMesh read_obj(std::istream& in, const std::string& name);
TriangleMesh read_obj(const std::string& path);
// `data` is the whole file (binary STL is told from ASCII by its exact size).
TriangleMesh read_stl_data(const std::string& data, const std::string& name);
TriangleMesh read_stl(const std::string& path);
// By extension, case-insensitive: .obj or .stl.
TriangleMesh read_surface_mesh(const std::string& path);

}  // namespace cosim::rigid
