// The mesh formats of io/mesh.h, each written here and nowhere else.

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fmt/format.h>

#include "core/error.h"
#include "io/mesh.h"
#include "io/temp_file.h"

namespace j4d {

namespace {

std::string lowerExt(const std::string& path) {
    std::string ext = std::filesystem::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return ext;
}

/// A temporary sibling written through stdio with every write checked, renamed by commit().
class MeshFile {
  public:
    explicit MeshFile(const std::string& path) : m_path(path), m_tmp(tempSibling(path)), m_guard(m_tmp) {
        m_f = std::fopen(m_tmp.c_str(), "wb");
        if (!m_f) throw RuntimeError(fmt::format("{}: cannot create: {}", path, std::strerror(errno)));
        std::setvbuf(m_f, nullptr, _IOFBF, 1 << 20);
    }
    ~MeshFile() {
        if (m_f) std::fclose(m_f);
        if (!m_committed) std::remove(m_tmp.c_str());
    }
    void write(const void* data, size_t n) {
        if (n && std::fwrite(data, 1, n, m_f) != n) fail();
    }
    void write(const std::string& s) { write(s.data(), s.size()); }
    template <class T>
    void put(const T& v) {
        write(&v, sizeof v);
    }
    void commit() {
        const bool bad = std::fflush(m_f) != 0 || std::ferror(m_f);
        const int closed = std::fclose(m_f);
        m_f = nullptr;
        if (bad || closed != 0) fail();
        commitTemporary(m_tmp, m_path);
        m_committed = true;
    }

  private:
    [[noreturn]] void fail() { throw RuntimeError(fmt::format("{}: write failed: {}", m_path, std::strerror(errno))); }
    std::string m_path, m_tmp;
    ScopedTemporary m_guard;
    std::FILE* m_f = nullptr;
    bool m_committed = false;
};

// Binary little-endian PLY 1.0: float x y z nx ny nz [uchar red green blue], then uchar-counted
// int vertex_indices (Blender, MeshLab, Houdini and slicers read these names).
void writePly(const TriangleMesh& m, const std::string& path) {
    const bool normals = !m.normals.empty(), colors = !m.colors.empty();
    MeshFile f(path);
    std::string header = fmt::format("ply\nformat binary_little_endian 1.0\ncomment julia4d {}\nelement vertex {}\n"
                                     "property float x\nproperty float y\nproperty float z\n",
                                     JULIA4D_VERSION, m.vertexCount());
    if (normals) header += "property float nx\nproperty float ny\nproperty float nz\n";
    if (colors) header += "property uchar red\nproperty uchar green\nproperty uchar blue\n";
    header += fmt::format("element face {}\nproperty list uchar int vertex_indices\nend_header\n", m.triangleCount());
    f.write(header);
    std::vector<unsigned char> buf;
    const size_t stride = 12 + (normals ? 12 : 0) + (colors ? 3 : 0);
    buf.reserve(stride * 4096);
    for (size_t v = 0; v < m.vertexCount(); ++v) {
        auto add = [&](const void* p, size_t n) {
            const auto* b = static_cast<const unsigned char*>(p);
            buf.insert(buf.end(), b, b + n);
        };
        add(&m.positions[v * 3], 12);
        if (normals) add(&m.normals[v * 3], 12);
        if (colors) add(&m.colors[v * 3], 3);
        if (buf.size() >= stride * 4096) f.write(buf.data(), buf.size()), buf.clear();
    }
    for (size_t t = 0; t < m.triangleCount(); ++t) {
        buf.push_back(3);
        const auto* b = reinterpret_cast<const unsigned char*>(&m.triangles[t * 3]);
        buf.insert(buf.end(), b, b + 12);
        if (buf.size() >= 13 * 4096) f.write(buf.data(), buf.size()), buf.clear();
    }
    f.write(buf.data(), buf.size());
    f.commit();
}

// Wavefront OBJ: "v x y z [r g b]" (colours in 0..1, the extension Blender, MeshLab and
// ZBrush read), "vn", and faces "f a//a b//b c//c" (1-based).
void writeObj(const TriangleMesh& m, const std::string& path) {
    const bool normals = !m.normals.empty(), colors = !m.colors.empty();
    MeshFile f(path);
    fmt::memory_buffer out;
    fmt::format_to(std::back_inserter(out), "# julia4d {}\n# {} vertices, {} triangles\n", JULIA4D_VERSION,
                   m.vertexCount(), m.triangleCount());
    auto flush = [&](bool force) {
        if (force || out.size() > (1 << 20)) f.write(out.data(), out.size()), out.clear();
    };
    for (size_t v = 0; v < m.vertexCount(); ++v) {
        const float* p = &m.positions[v * 3];
        if (colors) {
            const uint8_t* c = &m.colors[v * 3];
            fmt::format_to(std::back_inserter(out), "v {} {} {} {:.4g} {:.4g} {:.4g}\n", p[0], p[1], p[2], c[0] / 255.0,
                           c[1] / 255.0, c[2] / 255.0);
        } else {
            fmt::format_to(std::back_inserter(out), "v {} {} {}\n", p[0], p[1], p[2]);
        }
        flush(false);
    }
    if (normals)
        for (size_t v = 0; v < m.vertexCount(); ++v) {
            const float* n = &m.normals[v * 3];
            fmt::format_to(std::back_inserter(out), "vn {:.6g} {:.6g} {:.6g}\n", n[0], n[1], n[2]);
            flush(false);
        }
    for (size_t t = 0; t < m.triangleCount(); ++t) {
        const uint32_t a = m.triangles[t * 3] + 1, b = m.triangles[t * 3 + 1] + 1, c = m.triangles[t * 3 + 2] + 1;
        if (normals)
            fmt::format_to(std::back_inserter(out), "f {0}//{0} {1}//{1} {2}//{2}\n", a, b, c);
        else
            fmt::format_to(std::back_inserter(out), "f {} {} {}\n", a, b, c);
        flush(false);
    }
    flush(true);
    f.commit();
}

// Binary STL: an 80-byte header, the triangle count, then per triangle its unit normal (from the
// winding), three corners and a zero attribute word. Units are the mesh's (mm with --size-mm).
void writeStl(const TriangleMesh& m, const std::string& path) {
    if (m.triangleCount() > 0xffffffffu) throw RuntimeError(path + ": too many triangles for STL");
    MeshFile f(path);
    char header[80] = {};
    std::snprintf(header, sizeof header, "julia4d %s binary STL", JULIA4D_VERSION);
    f.write(header, sizeof header);
    f.put(uint32_t(m.triangleCount()));
    std::vector<unsigned char> buf;
    buf.reserve(50 * 4096);
    for (size_t t = 0; t < m.triangleCount(); ++t) {
        const float* p[3];
        for (int k = 0; k < 3; ++k) p[k] = &m.positions[size_t(m.triangles[t * 3 + size_t(k)]) * 3];
        float e1[3], e2[3], n[3];
        for (int c = 0; c < 3; ++c) e1[c] = p[1][c] - p[0][c], e2[c] = p[2][c] - p[0][c];
        n[0] = e1[1] * e2[2] - e1[2] * e2[1];
        n[1] = e1[2] * e2[0] - e1[0] * e2[2];
        n[2] = e1[0] * e2[1] - e1[1] * e2[0];
        const float len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
        for (float& c : n) c = len > 0 ? c / len : 0;
        auto add = [&](const void* q, size_t k) {
            const auto* b = static_cast<const unsigned char*>(q);
            buf.insert(buf.end(), b, b + k);
        };
        add(n, 12);
        for (int k = 0; k < 3; ++k) add(p[k], 12);
        const uint16_t attr = 0;
        add(&attr, 2);
        if (buf.size() >= 50 * 4096) f.write(buf.data(), buf.size()), buf.clear();
    }
    f.write(buf.data(), buf.size());
    f.commit();
}

}  // namespace

bool isMeshPath(const std::string& path) {
    const std::string ext = lowerExt(path);
    return ext == ".ply" || ext == ".obj" || ext == ".stl";
}

void writeMesh(const TriangleMesh& mesh, const std::string& path) {
    const std::string ext = lowerExt(path);
    if (ext == ".ply") return writePly(mesh, path);
    if (ext == ".obj") return writeObj(mesh, path);
    if (ext == ".stl") return writeStl(mesh, path);
    throw RuntimeError(fmt::format("{}: not a mesh format (.ply, .obj or .stl)", path));
}

}  // namespace j4d
