#include "core/VtkWriter.h"

#include "core/AtomicFile.h"
#include "core/Base64.h"

#include <charconv>
#include <cstring>
#include <set>

namespace spindrift {

namespace fs = std::filesystem;

namespace {

std::string xmlEscape(std::string_view s) {
    std::string out;
    for (char c : s) {
        switch (c) {
            case '&':
                out += "&amp;";
                break;
            case '<':
                out += "&lt;";
                break;
            case '>':
                out += "&gt;";
                break;
            case '"':
                out += "&quot;";
                break;
            default:
                out += c;
        }
    }
    return out;
}

// Legacy array names are single words.
std::string legacyName(std::string_view s) {
    std::string out(s);
    for (char& c : out) {
        if (c <= ' ' || c > '~') {
            c = '_';
        }
    }
    return out.empty() ? std::string("unnamed") : out;
}

std::size_t pointCount(const VtkPolyData& data) {
    if (!data.points) {
        throw Error("VTK writer: no points given");
    }
    if (data.points->type() != FieldType::vector) {
        throw Error("VTK writer: the points '" + data.points->name() +
                    "' must be a vectorField, found " + fieldClassName(data.points->type()));
    }
    const std::size_t n = data.points->size();
    std::set<std::string> names;
    for (const Field* f : data.pointData) {
        if (f->size() != n) {
            throw Error("VTK writer: field '" + f->name() + "' has " + std::to_string(f->size()) +
                        " values for " + std::to_string(n) + " points");
        }
        if (!names.insert(f->name()).second) {
            throw Error("VTK writer: two point arrays are named '" + f->name() + "'");
        }
    }
    const auto& conn = data.polygonConnectivity;
    const auto& offs = data.polygonOffsets;
    std::int32_t previous = 0;
    for (std::int32_t o : offs) {
        if (o < previous || static_cast<std::size_t>(o) > conn.size()) {
            throw Error("VTK writer: polygon offsets must grow and end within the connectivity");
        }
        previous = o;
    }
    if (!offs.empty() && static_cast<std::size_t>(offs.back()) != conn.size()) {
        throw Error("VTK writer: the last polygon offset must equal the connectivity size");
    }
    for (std::int32_t i : conn) {
        if (i < 0 || static_cast<std::size_t>(i) >= n) {
            throw Error("VTK writer: polygon point index " + std::to_string(i) +
                        " is out of range for " + std::to_string(n) + " points");
        }
    }
    return n;
}

const char* xmlType(const Field& f) {
    if (f.type() == FieldType::label) {
        return "Int32";
    }
    return f.isDouble() ? "Float64" : "Float32";
}

const char* legacyType(const Field& f) {
    if (f.type() == FieldType::label) {
        return "int";
    }
    return f.isDouble() ? "double" : "float";
}

// One data block as VTK reads base64 data with a UInt64 header: the header's byte count and
// the bytes each encoded on their own, so each starts on a 4-character group.
template <class T>
void appendEncodedBlock(std::string& out, const T* data, std::size_t count) {
    const std::uint64_t bytes = count * sizeof(T);
    appendBase64(out, &bytes, sizeof bytes);
    appendBase64(out, data, bytes);
}

void appendFieldBlock(std::string& out, const Field& f) {
    std::visit([&](const auto& v) { appendEncodedBlock(out, v.data(), v.size()); }, f.storage());
}

template <class T>
void appendBigEndian(std::string& out, const T* data, std::size_t count) {
    static_assert(sizeof(T) == 4 || sizeof(T) == 8);
    const std::size_t start = out.size();
    out.resize(start + count * sizeof(T));
    char* dst = out.data() + start;
    for (std::size_t i = 0; i < count; ++i) {
        if constexpr (sizeof(T) == 4) {
            std::uint32_t u;
            std::memcpy(&u, data + i, 4);
            u = __builtin_bswap32(u);
            std::memcpy(dst + 4 * i, &u, 4);
        } else {
            std::uint64_t u;
            std::memcpy(&u, data + i, 8);
            u = __builtin_bswap64(u);
            std::memcpy(dst + 8 * i, &u, 8);
        }
    }
}

void appendFieldBigEndian(std::string& out, const Field& f) {
    std::visit([&](const auto& v) { appendBigEndian(out, v.data(), v.size()); }, f.storage());
}

}  // namespace

void writeVtp(const fs::path& file, const VtkPolyData& data) {
    const std::size_t n = pointCount(data);
    const bool mesh = !data.polygonOffsets.empty();
    std::vector<std::int32_t> connectivity, cellOffsets;
    if (mesh) {
        connectivity = data.polygonConnectivity;
        cellOffsets = data.polygonOffsets;
    } else {
        connectivity.resize(n);
        cellOffsets.resize(n);
        for (std::size_t i = 0; i < n; ++i) {
            connectivity[i] = static_cast<std::int32_t>(i);
            cellOffsets[i] = static_cast<std::int32_t>(i + 1);
        }
    }

    std::string x;
    x += "<?xml version=\"1.0\"?>\n";
    x += "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" "
         "header_type=\"UInt64\">\n";
    x += "  <PolyData>\n";
    const std::string cells = std::to_string(cellOffsets.size());
    x += "    <Piece NumberOfPoints=\"" + std::to_string(n) + "\" NumberOfVerts=\"" +
         (mesh ? std::string("0") : cells) +
         "\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"" +
         (mesh ? cells : std::string("0")) + "\">\n";
    // One inline array: its attributes, then its block as the element's text.
    auto array = [&](const char* type, std::string_view name, int components, auto&& fill) {
        x += "        <DataArray type=\"";
        x += type;
        x += "\" Name=\"" + xmlEscape(name) + "\" NumberOfComponents=\"" +
             std::to_string(components) + "\" format=\"binary\">\n          ";
        fill();
        x += "\n        </DataArray>\n";
    };
    x += "      <PointData>\n";
    for (const Field* f : data.pointData) {
        array(xmlType(*f), f->name(), f->components(), [&] { appendFieldBlock(x, *f); });
    }
    x += "      </PointData>\n";
    x += "      <Points>\n";
    array(xmlType(*data.points), "Points", 3, [&] { appendFieldBlock(x, *data.points); });
    x += "      </Points>\n";
    const std::string cellTag = mesh ? "Polys" : "Verts";
    x += "      <" + cellTag + ">\n";
    array("Int32", "connectivity", 1,
          [&] { appendEncodedBlock(x, connectivity.data(), connectivity.size()); });
    array("Int32", "offsets", 1,
          [&] { appendEncodedBlock(x, cellOffsets.data(), cellOffsets.size()); });
    x += "      </" + cellTag + ">\n";
    x += "    </Piece>\n";
    x += "  </PolyData>\n";
    x += "</VTKFile>\n";
    writeFileAtomically(file, x);
}

void writeLegacyVtk(const fs::path& file, const VtkPolyData& data, std::string_view title) {
    const std::size_t n = pointCount(data);
    std::string head(title.substr(0, 255));
    for (char& c : head) {
        if (c == '\n' || c == '\r') {
            c = ' ';
        }
    }
    std::string out =
        "# vtk DataFile Version 3.0\n" + head + "\nBINARY\nDATASET UNSTRUCTURED_GRID\n";
    out += "POINTS " + std::to_string(n) + " " + legacyType(*data.points) + "\n";
    appendFieldBigEndian(out, *data.points);
    out += "\n";

    // Cells: `k i0 ... ik-1` per cell, then one type per cell.
    std::vector<std::int32_t> cells, types;
    if (data.polygonOffsets.empty()) {
        cells.reserve(2 * n);
        for (std::size_t i = 0; i < n; ++i) {
            cells.push_back(1);
            cells.push_back(static_cast<std::int32_t>(i));
        }
        types.assign(n, 1);  // VTK_VERTEX
    } else {
        std::int32_t begin = 0;
        for (std::int32_t end : data.polygonOffsets) {
            cells.push_back(end - begin);
            for (std::int32_t j = begin; j < end; ++j) {
                cells.push_back(data.polygonConnectivity[static_cast<std::size_t>(j)]);
            }
            types.push_back(end - begin == 3 ? 5 : 7);  // VTK_TRIANGLE, VTK_POLYGON
            begin = end;
        }
    }
    out += "CELLS " + std::to_string(types.size()) + " " + std::to_string(cells.size()) + "\n";
    appendBigEndian(out, cells.data(), cells.size());
    out += "\nCELL_TYPES " + std::to_string(types.size()) + "\n";
    appendBigEndian(out, types.data(), types.size());
    out += "\n";

    if (n > 0 && !data.pointData.empty()) {
        out += "POINT_DATA " + std::to_string(n) + "\n";
        for (const Field* f : data.pointData) {
            const std::string name = legacyName(f->name());
            if (f->type() == FieldType::vector) {
                out += "VECTORS " + name + " " + legacyType(*f) + "\n";
            } else {
                out += "SCALARS " + name + " " + legacyType(*f) + " 1\nLOOKUP_TABLE default\n";
            }
            appendFieldBigEndian(out, *f);
            out += "\n";
        }
    }
    writeFileAtomically(file, out);
}

void writePvd(const fs::path& file, const std::vector<PvdEntry>& entries) {
    std::string x =
        "<?xml version=\"1.0\"?>\n"
        "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
        "  <Collection>\n";
    for (const PvdEntry& e : entries) {
        // The shortest spelling that reads back to the same double: 0.1, not 0.1000000000001.
        char time[64];
        const auto r = std::to_chars(time, time + sizeof time, e.time);
        x += "    <DataSet timestep=\"" + std::string(time, r.ptr) +
             "\" group=\"\" part=\"0\" file=\"" + xmlEscape(e.file) + "\"/>\n";
    }
    x += "  </Collection>\n</VTKFile>\n";
    writeFileAtomically(file, x);
}

}  // namespace spindrift
