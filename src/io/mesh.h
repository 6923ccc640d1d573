#pragma once
// Triangle meshes and the formats they are written in (julia4d mesh): binary PLY (positions,
// normals, optional 8-bit sRGB vertex colours), Wavefront OBJ (positions, normals; colours as the
// common "v x y z r g b" extension) and binary STL (facet normals, no colours). Each format is
// written in io/mesh_write.cpp, under a temporary name renamed when whole.

#include <cstdint>
#include <string>
#include <vector>

namespace j4d {

struct TriangleMesh {
    std::vector<float> positions;   // x y z per vertex
    std::vector<float> normals;     // unit x y z per vertex (empty: none)
    std::vector<uint8_t> colors;    // sRGB r g b per vertex (empty: none)
    std::vector<uint32_t> triangles;  // three vertex indices per face, counter-clockwise seen from outside

    size_t vertexCount() const { return positions.size() / 3; }
    size_t triangleCount() const { return triangles.size() / 3; }
};

/// True if writeMesh() knows the extension of `path` (.ply, .obj, .stl; any case).
bool isMeshPath(const std::string& path);

/// Writes `mesh` in the format of `path`'s extension, whole or not at all (RuntimeError).
void writeMesh(const TriangleMesh& mesh, const std::string& path);

}  // namespace j4d
