#include "core/VtkWriter.h"

#include "common/TestDir.h"
#include "core/Base64.h"

#include <gtest/gtest.h>

#include <cstring>
#include <regex>

namespace spindrift {
namespace {

namespace fs = std::filesystem;

// The bytes of the inline array `name` (format="binary"): a base64 UInt64 byte count
// (12 characters), then the base64 of that many bytes.
std::string arrayBytes(const std::string& file, const std::string& name) {
    std::smatch m;
    const std::regex r("<DataArray [^>]*Name=\"" + name +
                       "\"[^>]*format=\"binary\">\\s*([A-Za-z0-9+/=]*)\\s*</DataArray>");
    EXPECT_TRUE(std::regex_search(file, m, r)) << name;
    const std::string text = m[1];
    const std::string header = decodeBase64(std::string_view(text).substr(0, 12));
    std::uint64_t bytes = 0;
    std::memcpy(&bytes, header.data(), 8);
    const std::size_t encoded = (bytes + 2) / 3 * 4;
    EXPECT_EQ(text.size(), 12 + encoded) << name;
    return decodeBase64(std::string_view(text).substr(12, encoded));
}

template <class T>
std::vector<T> asValues(const std::string& bytes) {
    std::vector<T> v(bytes.size() / sizeof(T));
    std::memcpy(v.data(), bytes.data(), v.size() * sizeof(T));
    return v;
}

template <class T>
T bigEndianAt(const std::string& file, std::size_t at) {
    unsigned char b[sizeof(T)];
    for (std::size_t i = 0; i < sizeof(T); ++i) {
        b[i] = static_cast<unsigned char>(file[at + sizeof(T) - 1 - i]);
    }
    T v;
    std::memcpy(&v, b, sizeof(T));
    return v;
}

struct Particles {
    Field positions =
        Field::vectors("positions", std::vector<float>{0, 0, 0, 1, 2, 3, -1, 0.5f, 2});
    Field u = Field::vectors("U", std::vector<double>{1, 0, 0, 0, 1, 0, 0, 0, 1});
    Field rho = Field::scalars("rho", std::vector<float>{1000, 1001, 999});
    Field id = Field::labels("id", {7, 8, 9});
    VtkPolyData data() const { return {&positions, {&u, &rho, &id}, {}, {}}; }
};

TEST(VtkWriter, VtpHoldsPointsArraysAndVertexCells) {
    test::TestDir dir;
    const Particles p;
    writeVtp(dir / "set" / "fluid_0.1.vtp", p.data());
    const std::string f = readFileBytes(dir / "set" / "fluid_0.1.vtp");
    EXPECT_NE(f.find("<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" "
                     "header_type=\"UInt64\">"),
              std::string::npos);
    EXPECT_NE(f.find("NumberOfPoints=\"3\" NumberOfVerts=\"3\""), std::string::npos);
    EXPECT_NE(f.find("type=\"Float64\" Name=\"U\" NumberOfComponents=\"3\""), std::string::npos);
    EXPECT_NE(f.find("type=\"Float32\" Name=\"rho\" NumberOfComponents=\"1\""), std::string::npos);
    EXPECT_NE(f.find("type=\"Int32\" Name=\"id\""), std::string::npos);
    EXPECT_EQ(asValues<float>(arrayBytes(f, "Points")), p.positions.values<float>());
    EXPECT_EQ(asValues<double>(arrayBytes(f, "U")), p.u.values<double>());
    EXPECT_EQ(asValues<float>(arrayBytes(f, "rho")), p.rho.values<float>());
    EXPECT_EQ(asValues<std::int32_t>(arrayBytes(f, "id")), (std::vector<std::int32_t>{7, 8, 9}));
    EXPECT_EQ(asValues<std::int32_t>(arrayBytes(f, "connectivity")),
              (std::vector<std::int32_t>{0, 1, 2}));
    EXPECT_EQ(asValues<std::int32_t>(arrayBytes(f, "offsets")),
              (std::vector<std::int32_t>{1, 2, 3}));
    // No temporary is left next to it.
    EXPECT_EQ(std::distance(fs::directory_iterator(dir / "set"), fs::directory_iterator()), 1);
}

TEST(VtkWriter, LegacyIsBigEndianUnstructuredGridOfVertices) {
    test::TestDir dir;
    const Particles p;
    writeLegacyVtk(dir / "fluid_0.1.vtk", p.data(), "fluid\nt = 0.1");
    const std::string f = readFileBytes(dir / "fluid_0.1.vtk");
    const std::string head =
        "# vtk DataFile Version 3.0\nfluid t = 0.1\nBINARY\nDATASET UNSTRUCTURED_GRID\n"
        "POINTS 3 float\n";
    ASSERT_EQ(f.rfind(head, 0), 0u) << f.substr(0, 120);
    // Point 1 is (1 2 3), stored big-endian.
    EXPECT_EQ(bigEndianAt<float>(f, head.size() + 12), 1.0f);
    EXPECT_EQ(bigEndianAt<float>(f, head.size() + 20), 3.0f);
    const std::size_t cells = f.find("\nCELLS 3 6\n");
    ASSERT_NE(cells, std::string::npos);
    EXPECT_EQ(bigEndianAt<std::int32_t>(f, cells + 11), 1);       // one point per cell
    EXPECT_EQ(bigEndianAt<std::int32_t>(f, cells + 11 + 20), 2);  // cell 2's point
    const std::size_t types = f.find("\nCELL_TYPES 3\n");
    ASSERT_NE(types, std::string::npos);
    EXPECT_EQ(bigEndianAt<std::int32_t>(f, types + 14), 1);  // VTK_VERTEX
    const std::size_t vectors = f.find("\nVECTORS U double\n");
    ASSERT_NE(vectors, std::string::npos);
    EXPECT_EQ(bigEndianAt<double>(f, vectors + 18 + 8 * 4), 1.0);  // U of point 1 is (0 1 0)
    const std::size_t rho = f.find("\nSCALARS rho float 1\nLOOKUP_TABLE default\n");
    ASSERT_NE(rho, std::string::npos);
    EXPECT_EQ(bigEndianAt<float>(f, rho + 42 + 4), 1001.0f);
    const std::size_t id = f.find("\nSCALARS id int 1\nLOOKUP_TABLE default\n");
    ASSERT_NE(id, std::string::npos);
    EXPECT_EQ(bigEndianAt<std::int32_t>(f, id + 39 + 8), 9);
    EXPECT_NE(f.find("\nPOINT_DATA 3\n"), std::string::npos);
}

TEST(VtkWriter, MeshesGetPolygons) {
    test::TestDir dir;
    const Field points =
        Field::vectors("positions", std::vector<float>{0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0});
    const VtkPolyData quad{&points, {}, {0, 1, 2, 0, 2, 3}, {3, 6}};
    writeVtp(dir / "m.vtp", quad);
    const std::string f = readFileBytes(dir / "m.vtp");
    EXPECT_NE(f.find("NumberOfVerts=\"0\""), std::string::npos);
    EXPECT_NE(f.find("NumberOfPolys=\"2\""), std::string::npos);
    EXPECT_NE(f.find("<Polys>"), std::string::npos);
    writeLegacyVtk(dir / "m.vtk", quad, "mesh");
    EXPECT_NE(readFileBytes(dir / "m.vtk").find("\nCELLS 2 8\n"), std::string::npos);
    const VtkPolyData bad{&points, {}, {0, 1, 7}, {3}};
    EXPECT_THROW(writeVtp(dir / "bad.vtp", bad), Error);
}

TEST(VtkWriter, RejectsInconsistentData) {
    test::TestDir dir;
    const Particles p;
    const Field shortField = Field::scalars("p", std::vector<float>{1, 2});
    try {
        writeVtp(dir / "x.vtp", {&p.positions, {&shortField}, {}, {}});
        FAIL();
    } catch (const Error& e) {
        EXPECT_STREQ(e.what(), "VTK writer: field 'p' has 2 values for 3 points");
    }
    EXPECT_THROW(writeVtp(dir / "x.vtp", {&p.rho, {}, {}, {}}), Error);
    EXPECT_THROW(writeLegacyVtk(dir / "x.vtk", {&p.positions, {&p.rho, &p.rho}, {}, {}}, "t"),
                 Error);
    EXPECT_FALSE(fs::exists(dir / "x.vtp"));
}

TEST(VtkWriter, PvdListsTheSeries) {
    test::TestDir dir;
    writePvd(dir / "fluid.pvd", {{0, "fluid/fluid_0.vtp"}, {0.1, "fluid/fluid_0.1.vtp"}});
    const std::string f = readFileBytes(dir / "fluid.pvd");
    EXPECT_NE(f.find("<VTKFile type=\"Collection\""), std::string::npos);
    EXPECT_NE(f.find("<DataSet timestep=\"0\" group=\"\" part=\"0\" file=\"fluid/fluid_0.vtp\"/>"),
              std::string::npos);
    EXPECT_NE(f.find("<DataSet timestep=\"0.1\" group=\"\" part=\"0\" "
                     "file=\"fluid/fluid_0.1.vtp\"/>"),
              std::string::npos)
        << f;
}

}  // namespace
}  // namespace spindrift
