#include "geometry/PlyReader.h"

#include "core/Error.h"
#include "core/Parallel.h"
#include "geometry/FileExtension.h"

#include <algorithm>
#include <atomic>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

namespace spindrift::geometry {

namespace fs = std::filesystem;

namespace {

static_assert(std::endian::native == std::endian::little,
              "the direct PLY reader copies little-endian bytes as they are");

struct FileCloser {
    void operator()(std::FILE* f) const {
        if (f) {
            std::fclose(f);
        }
    }
};
using FilePtr = std::unique_ptr<std::FILE, FileCloser>;

[[noreturn]] void fail(const fs::path& file, const std::string& what) {
    throw Error::at({file.string(), 0}, "", "cannot read PLY: " + what);
}

std::string trim(const std::string& s) {
    const auto b = s.find_first_not_of(" \t\r\n");
    const auto e = s.find_last_not_of(" \t\r\n");
    return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
}

bool isStandard(const std::string& n) {
    return n == "x" || n == "y" || n == "z" || n == "nx" || n == "ny" || n == "nz";
}

/// Bytes of a PLY scalar type in a binary file; 0 for a name that is not one.
std::size_t scalarSize(const std::string& t) {
    if (t == "char" || t == "uchar" || t == "int8" || t == "uint8")
        return 1;
    if (t == "short" || t == "ushort" || t == "int16" || t == "uint16")
        return 2;
    if (t == "int" || t == "uint" || t == "int32" || t == "uint32" || t == "float" ||
        t == "float32")
        return 4;
    if (t == "double" || t == "float64")
        return 8;
    return 0;
}

bool isIntegerType(const std::string& t) {
    return scalarSize(t) > 0 && t != "float" && t != "float32" && t != "double" && t != "float64";
}

/// A PLY header as written: the one parse both readers start from.
struct PlyHeader {
    struct Property {
        std::string name;
        std::string type;       ///< scalar type, or the item type of a list
        std::string countType;  ///< empty unless a list
    };
    struct Element {
        std::string name;
        std::size_t count = 0;
        std::vector<Property> properties;
    };
    std::string format;
    std::vector<Element> elements;
    std::streamoff dataOffset = 0;  ///< bytes of header
    std::uintmax_t fileSize = 0;    ///< bytes of header and data

    /// Whether the vertex element has scalar properties beyond position and normal.
    bool hasVertexAttributes() const {
        for (const Element& e : elements) {
            if (e.name == "vertex") {
                for (const Property& p : e.properties) {
                    if (!isStandard(p.name) && p.countType.empty()) {
                        return true;
                    }
                }
            }
        }
        return false;
    }
};

/// Parses the header of `file`. Throws spindrift::Error naming the file when it is not a
/// PLY header.
PlyHeader parseHeader(const fs::path& file) {
    std::ifstream in(file, std::ios::binary);
    if (!in) {
        fail(file, "no such file or not readable");
    }
    std::string line;
    std::getline(in, line);
    if (trim(line) != "ply") {
        fail(file, "not a PLY file (first line is not 'ply')");
    }
    PlyHeader h;
    while (std::getline(in, line)) {
        std::istringstream words(trim(line));
        std::string key;
        words >> key;
        if (key == "format") {
            words >> h.format;
        } else if (key == "element") {
            // The count sizes what the readers allocate: a word that is not a plain unsigned
            // number ("-1", "4x") must not become one.
            PlyHeader::Element e;
            std::string count;
            words >> e.name >> count;
            const auto [end, ec] =
                std::from_chars(count.data(), count.data() + count.size(), e.count);
            if (count.empty() || ec != std::errc{} || end != count.data() + count.size()) {
                fail(file, "element '" + e.name + "': expected a count, found '" + count + "'");
            }
            h.elements.push_back(e);
        } else if (key == "property") {
            if (h.elements.empty()) {
                fail(file, "property before any element");
            }
            PlyHeader::Property p;
            words >> p.type;
            if (p.type == "list") {
                words >> p.countType >> p.type;
            }
            words >> p.name;
            if (scalarSize(p.type) == 0) {
                fail(file, "property '" + p.name + "': unknown type '" + p.type + "'");
            }
            if (p.countType.size() > 0 && !isIntegerType(p.countType)) {
                fail(file, "property '" + p.name +
                               "': a list's count type must be an integer "
                               "type, found '" +
                               p.countType + "'");
            }
            h.elements.back().properties.push_back(p);
        } else if (key == "end_header") {
            std::error_code ec;
            h.fileSize = fs::file_size(file, ec);
            const std::streamoff at = in.tellg();
            // At the end of the file (no data, no newline) tellg has no position to give.
            h.dataOffset = at >= 0 ? at : static_cast<std::streamoff>(h.fileSize);
            if (ec || h.fileSize < std::uintmax_t(h.dataOffset)) {
                fail(file, "cannot take the file's size");
            }
            return h;
        }
    }
    fail(file, "no end_header");
}

/// What the direct reader needs from a header it accepts.
struct Layout {
    std::size_t vertexCount = 0;
    std::size_t faceCount = 0;
    std::vector<std::string> vertexProperties;  ///< float scalars, in file order
    bool faceFirst = false;                     ///< the face element precedes the vertices
    std::streamoff dataOffset = 0;              ///< bytes of header
};

/// The layout of `h` for the direct reader, or the reason it is not one.
std::optional<Layout> directLayout(const PlyHeader& h, std::string& whyNot) {
    if (h.format != "binary_little_endian") {
        whyNot = "format '" + h.format + "' (the direct reader takes binary_little_endian)";
        return std::nullopt;
    }
    Layout layout;
    layout.dataOffset = h.dataOffset;
    bool sawVertex = false;
    bool sawFace = false;
    for (const PlyHeader::Element& e : h.elements) {
        if (e.name == "vertex") {
            sawVertex = true;
            layout.vertexCount = e.count;
            for (const PlyHeader::Property& p : e.properties) {
                if (!p.countType.empty() || (p.type != "float" && p.type != "float32")) {
                    whyNot = "vertex property '" + p.name + "' of type " + p.type;
                    return std::nullopt;
                }
                layout.vertexProperties.push_back(p.name);
            }
        } else if (e.name == "face") {
            sawFace = true;
            layout.faceCount = e.count;
            layout.faceFirst = !sawVertex;
            const auto& ps = e.properties;
            const bool indices =
                ps.size() == 1 && (ps[0].name == "vertex_indices" || ps[0].name == "vertex_index");
            if (!indices || (ps[0].countType != "uchar" && ps[0].countType != "uint8") ||
                (ps[0].type != "int" && ps[0].type != "int32" && ps[0].type != "uint" &&
                 ps[0].type != "uint32")) {
                whyNot = "face property other than one 'list uchar int vertex_indices'";
                return std::nullopt;
            }
        } else if (e.count > 0) {
            whyNot = "element '" + e.name + "'";
            return std::nullopt;
        }
    }
    const auto has = [&](const char* n) {
        return std::find(layout.vertexProperties.begin(), layout.vertexProperties.end(), n) !=
               layout.vertexProperties.end();
    };
    if (!sawVertex || !has("x") || !has("y") || !has("z")) {
        whyNot = "no vertex element with x, y, z";
        return std::nullopt;
    }
    if (!sawFace) {
        whyNot = "no face element with vertex_indices";
        return std::nullopt;
    }
    return layout;
}

/// Unpacks the vertex block (#V x #properties floats) into `mesh`.
void unpackVertices(const Layout& layout, const unsigned char* data, TriangleMesh& mesh) {
    const std::size_t n = layout.vertexCount;
    const std::size_t stride = 4 * layout.vertexProperties.size();
    int offsetOf[3] = {-1, -1, -1};
    int normalOf[3] = {-1, -1, -1};
    std::vector<std::pair<std::size_t, std::vector<float>*>> extra;
    mesh.vertices.resize(n);
    for (std::size_t k = 0; k < layout.vertexProperties.size(); ++k) {
        const std::string& p = layout.vertexProperties[k];
        if (p == "x" || p == "y" || p == "z") {
            offsetOf[p[0] - 'x'] = int(4 * k);
        } else if (p == "nx" || p == "ny" || p == "nz") {
            normalOf[p[1] - 'x'] = int(4 * k);
        } else {
            auto& values = mesh.attributes[p];
            values.resize(n);
            extra.emplace_back(4 * k, &values);
        }
    }
    const bool normals = normalOf[0] >= 0 && normalOf[1] >= 0 && normalOf[2] >= 0;
    if (normals) {
        mesh.normals.resize(n);
    }
    parallelFor(0, std::int64_t(n), [&](std::int64_t i) {
        const unsigned char* v = data + std::size_t(i) * stride;
        for (int c = 0; c < 3; ++c) {
            std::memcpy(&mesh.vertices[i][c], v + offsetOf[c], 4);
        }
        if (normals) {
            for (int c = 0; c < 3; ++c) {
                std::memcpy(&mesh.normals[i][c], v + normalOf[c], 4);
            }
        }
        for (const auto& [offset, values] : extra) {
            std::memcpy(&(*values)[i], v + offset, 4);
        }
    });
}

/// Unpacks the face block; returns the bytes it used, or 0 when it runs past `size`.
std::size_t unpackFaces(const Layout& layout,
                        const unsigned char* data,
                        std::size_t size,
                        TriangleMesh& mesh) {
    const std::size_t n = layout.faceCount;
    constexpr std::size_t triangleBytes = 1 + 3 * 4;
    // sphSurface writes triangles only: each face is 13 bytes, unpacked in parallel. Any other
    // corner count sends the whole block through the sequential polygon path.
    if (n <= size / triangleBytes) {
        std::atomic<bool> allTriangles = true;
        mesh.triangles.resize(n);
        parallelFor(0, std::int64_t(n), [&](std::int64_t i) {
            const unsigned char* f = data + std::size_t(i) * triangleBytes;
            if (f[0] != 3) {
                allTriangles.store(false, std::memory_order_relaxed);
                return;
            }
            std::int32_t idx[3];
            std::memcpy(idx, f + 1, sizeof idx);
            mesh.triangles[i] = {idx[0], idx[1], idx[2]};
        });
        if (allTriangles) {
            return n * triangleBytes;
        }
    }
    mesh.triangles.clear();
    if (n > size) {
        return 0;  // each face takes at least its corner count's byte
    }
    mesh.triangles.reserve(n);
    std::size_t at = 0;
    std::vector<std::int32_t> poly;
    for (std::size_t i = 0; i < n; ++i) {
        if (at >= size) {
            return 0;
        }
        const std::size_t corners = data[at++];
        if (at + 4 * corners > size) {
            return 0;
        }
        if (corners < 3) {
            at += 4 * corners;  // a point or an edge: bounds nothing (and an empty poly's
            continue;           // data() may be null, which memcpy must not be given)
        }
        poly.resize(corners);
        std::memcpy(poly.data(), data + at, 4 * corners);
        at += 4 * corners;
        // Fan triangulation: PLY polygons are convex in practice (quads from meshers).
        for (std::size_t k = 2; k < corners; ++k) {
            mesh.triangles.push_back({poly[0], poly[k - 1], poly[k]});
        }
    }
    return at;
}

/// The reader for every other PLY, ascii and binary of either byte order, any scalar types,
/// attributes kept (assimp drops them): one value at a time.
class GeneralReader {
public:
    GeneralReader(const fs::path& file, const PlyHeader& header)
        : file_(file)
        , in_(file, std::ios::binary)
        , format_(header.format)
        , elements_(header.elements)
        , fileSize_(header.fileSize) {
        if (!in_ || !in_.seekg(header.dataOffset)) {
            fail("cannot open file");
        }
    }

    TriangleMesh read() {
        if (format_ != "ascii" && format_ != "binary_little_endian" &&
            format_ != "binary_big_endian") {
            fail("unknown PLY format '" + format_ + "'");
        }
        TriangleMesh mesh;
        for (const PlyHeader::Element& e : elements_) {
            if (e.properties.empty()) {
                // Nothing to read, whatever the count; vertices must have a position.
                if (e.name == "vertex" && e.count > 0) {
                    fail("element 'vertex' has no properties");
                }
                continue;
            }
            checkCount(e);
            if (e.name == "vertex") {
                readVertices(e, mesh);
            } else if (e.name == "face") {
                readFaces(e, mesh);
            } else {
                for (std::size_t i = 0; i < e.count; ++i) {
                    for (const PlyHeader::Property& p : e.properties) {
                        skip(p);
                    }
                }
            }
        }
        return mesh;
    }

private:
    [[noreturn]] void fail(const std::string& what) const { geometry::fail(file_, what); }

    /// Bytes from the reading position to the end of the file.
    std::uintmax_t bytesLeft() {
        const std::streamoff at = in_.tellg();
        return at >= 0 && std::uintmax_t(at) <= fileSize_ ? fileSize_ - std::uintmax_t(at) : 0;
    }

    /// The element's items must fit in what is left of the file (each property takes at least
    /// one byte, or its binary size), before anything is allocated for them: a count is only
    /// a claim of the file's.
    void checkCount(const PlyHeader::Element& e) {
        std::uintmax_t itemBytes = 0;
        for (const PlyHeader::Property& p : e.properties) {
            itemBytes +=
                format_ == "ascii" ? 1 : scalarSize(p.countType.empty() ? p.type : p.countType);
        }
        listLimit_ = bytesLeft();
        if (e.count > listLimit_ / itemBytes) {
            fail("truncated data: element '" + e.name + "' has " + std::to_string(e.count) +
                 " items of at least " + std::to_string(itemBytes) +
                 (itemBytes == 1 ? " byte" : " bytes") + ", but only " +
                 std::to_string(listLimit_) + " bytes are left");
        }
    }

    /// A list's length: a whole number that what is left of the file can hold.
    std::size_t listLength(const std::string& type) {
        const double n = value(type);
        if (!(n >= 0) || n != std::floor(n) || n > double(listLimit_)) {
            std::ostringstream m;
            m << "list length " << n << " is not a count the rest of the file can hold";
            fail(m.str());
        }
        return static_cast<std::size_t>(n);
    }

    /// A vertex index: a whole number within int (checkConsistent checks the range).
    int vertexIndex(const std::string& type) {
        const double v = value(type);
        if (!(v >= double(std::numeric_limits<int>::min()) &&
              v <= double(std::numeric_limits<int>::max())) ||
            v != std::floor(v)) {
            std::ostringstream m;
            m << "vertex index " << v << " is not an integer of at most 32 bits";
            fail(m.str());
        }
        return static_cast<int>(v);
    }

    double value(const std::string& type) {
        if (format_ == "ascii") {
            double v = 0;
            if (!(in_ >> v)) {
                fail("truncated data");
            }
            return v;
        }
        const std::size_t n = scalarSize(type);  // the header parser checked the type
        unsigned char b[8];
        if (n == 0 || n > sizeof b) {
            fail("unknown type '" + type + "'");
        }
        if (!in_.read(reinterpret_cast<char*>(b), static_cast<std::streamsize>(n))) {
            fail("truncated data");
        }
        const bool swap =
            (format_ == "binary_big_endian") == (std::endian::native == std::endian::little);
        if (swap) {
            std::reverse(b, b + n);
        }
        auto as = [&b]<class T>(T) {
            T v;
            std::memcpy(&v, b, sizeof(T));
            return static_cast<double>(v);
        };
        if (type == "char" || type == "int8")
            return as(std::int8_t{});
        if (type == "uchar" || type == "uint8")
            return as(std::uint8_t{});
        if (type == "short" || type == "int16")
            return as(std::int16_t{});
        if (type == "ushort" || type == "uint16")
            return as(std::uint16_t{});
        if (type == "int" || type == "int32")
            return as(std::int32_t{});
        if (type == "uint" || type == "uint32")
            return as(std::uint32_t{});
        if (type == "float" || type == "float32")
            return as(float{});
        return as(double{});
    }

    void skip(const PlyHeader::Property& p) {
        if (p.countType.empty()) {
            value(p.type);
            return;
        }
        const std::size_t n = listLength(p.countType);
        for (std::size_t k = 0; k < n; ++k) {
            value(p.type);
        }
    }

    void readVertices(const PlyHeader::Element& e, TriangleMesh& mesh) {
        mesh.vertices.resize(e.count, Vec3f::Zero());
        bool hasNormals = false;
        for (const PlyHeader::Property& p : e.properties) {
            if (p.name == "nx" || p.name == "ny" || p.name == "nz") {
                hasNormals = true;  // any component: each is stored into normals
            } else if (!isStandard(p.name) && p.countType.empty()) {
                mesh.attributes[p.name].resize(e.count);
            }
        }
        if (hasNormals) {
            mesh.normals.resize(e.count, Vec3f::Zero());
        }
        for (std::size_t i = 0; i < e.count; ++i) {
            for (const PlyHeader::Property& p : e.properties) {
                if (!p.countType.empty()) {
                    skip(p);
                    continue;
                }
                const auto v = static_cast<float>(value(p.type));
                if (p.name == "x")
                    mesh.vertices[i].x() = v;
                else if (p.name == "y")
                    mesh.vertices[i].y() = v;
                else if (p.name == "z")
                    mesh.vertices[i].z() = v;
                else if (p.name == "nx")
                    mesh.normals[i].x() = v;
                else if (p.name == "ny")
                    mesh.normals[i].y() = v;
                else if (p.name == "nz")
                    mesh.normals[i].z() = v;
                else
                    mesh.attributes[p.name][i] = v;
            }
        }
    }

    void readFaces(const PlyHeader::Element& e, TriangleMesh& mesh) {
        std::vector<int> poly;
        for (std::size_t i = 0; i < e.count; ++i) {
            for (const PlyHeader::Property& p : e.properties) {
                if (p.countType.empty() ||
                    (p.name != "vertex_indices" && p.name != "vertex_index")) {
                    skip(p);
                    continue;
                }
                const std::size_t n = listLength(p.countType);
                poly.resize(n);
                for (std::size_t k = 0; k < n; ++k) {
                    poly[k] = vertexIndex(p.type);
                }
                // Fan triangulation: PLY polygons are convex in practice (quads from meshers).
                for (std::size_t k = 2; k < n; ++k) {
                    mesh.triangles.push_back({poly[0], poly[k - 1], poly[k]});
                }
            }
        }
    }

    fs::path file_;
    std::ifstream in_;
    std::string format_;
    std::vector<PlyHeader::Element> elements_;
    std::uintmax_t fileSize_ = 0;
    std::uintmax_t listLimit_ = 0;  ///< bytes left at the start of the current element
};

}  // namespace

bool PlyReader::canRead(const fs::path& file) {
    try {
        std::string whyNot;
        return directLayout(parseHeader(file), whyNot).has_value();
    } catch (const Error&) {
        return false;
    }
}

bool PlyReader::hasVertexAttributes(const fs::path& file) {
    return parseHeader(file).hasVertexAttributes();
}

TriangleMesh PlyReader::readAny(const fs::path& file) {
    const PlyHeader header = parseHeader(file);
    return GeneralReader(file, header).read();
}

TriangleMesh PlyReader::read(const fs::path& file) {
    FilePtr f(std::fopen(file.c_str(), "rb"));
    if (!f) {
        fail(file, "no such file or not readable");
    }
    std::string whyNot;
    const std::optional<Layout> layout = directLayout(parseHeader(file), whyNot);
    if (!layout) {
        fail(file, whyNot);
    }
    if (std::fseek(f.get(), static_cast<long>(layout->dataOffset), SEEK_SET) != 0) {
        fail(file, "read error");
    }
    std::error_code ec;
    const auto fileSize = fs::file_size(file, ec);
    if (ec || fileSize < std::uintmax_t(layout->dataOffset)) {
        fail(file, "cannot take the file's size");
    }
    std::vector<unsigned char> data(fileSize - std::uintmax_t(layout->dataOffset));
    if (std::fread(data.data(), 1, data.size(), f.get()) != data.size()) {
        fail(file, "read error");
    }
    const std::size_t vertexStride = 4 * layout->vertexProperties.size();
    TriangleMesh mesh;
    std::size_t at = 0;
    const auto vertices = [&] {
        // Divided, not multiplied: a hostile count must not wrap the product around.
        if (layout->vertexCount > (data.size() - at) / vertexStride) {
            fail(file, "truncated data: expected " + std::to_string(layout->vertexCount) +
                           " vertices of " + std::to_string(layout->vertexProperties.size()) +
                           " floats");
        }
        unpackVertices(*layout, data.data() + at, mesh);
        at += layout->vertexCount * vertexStride;
    };
    const auto faces = [&] {
        const std::size_t used = unpackFaces(*layout, data.data() + at, data.size() - at, mesh);
        if (used == 0 && layout->faceCount > 0) {
            fail(file, "truncated data: expected " + std::to_string(layout->faceCount) + " faces");
        }
        at += used;
    };
    if (layout->faceFirst) {
        faces();
        vertices();
    } else {
        vertices();
        faces();
    }
    if (mesh.triangles.empty()) {
        fail(file, "no triangles in the file");
    }
    mesh.checkConsistent(file.string());
    return mesh;
}

TriangleMesh PlyReader::load(const fs::path& file) {
    if (lowerExtension(file) == ".ply" && canRead(file)) {
        return read(file);
    }
    return TriangleMesh::load(file);
}

}  // namespace spindrift::geometry
