#pragma once

#include "core/FieldIO.h"

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace spindrift {

/// Points with point arrays, as one VTK data set: particles (one vertex cell per point) or,
/// with polygons, a surface mesh.
struct VtkPolyData {
    const Field* points = nullptr;        ///< a vectorField (float or double): coordinates, m
    std::vector<const Field*> pointData;  ///< each one value per point; names must differ
    /// Meshes: the point indices of every polygon, one polygon after another. Empty for a
    /// particle set, which gets one vertex cell per point.
    std::vector<std::int32_t> polygonConnectivity;
    /// Meshes: the end of each polygon in polygonConnectivity (VTK's `offsets`).
    std::vector<std::int32_t> polygonOffsets;
};

/// Writers for the VTK formats ParaView, VisIt and splashsurf read (VTK file formats,
/// Kitware, "VTK User's Guide" 11th ed., ch. 19), written without VTK itself.
///
/// - writeVtp: XML PolyData, each array inline in `format="binary"` (base64 of a UInt64
///   byte count, then of the little-endian bytes); label fields are Int32, scalars and
///   vectors Float32 or Float64 as stored, vectors with 3 components. Not appended data:
///   ParaView 5.11's readers stop expat at `<AppendedData>` and fake the document's end,
///   which expat 2.6's reparse deferral (Debian's libexpat1 2.5.0-1+deb12u2 and later)
///   turns into "junk after document element" whatever the block's encoding. Inline
///   base64 is well-formed XML that any parser reads to the end, for a third more bytes.
/// - writeLegacyVtk: legacy `# vtk DataFile Version 3.0` BINARY (big-endian, as the format
///   requires), an UNSTRUCTURED_GRID of VTK_VERTEX cells (particles) or polygons (meshes),
///   which ParaView and splashsurf read alike.
/// - writePvd: a ParaView collection (`.pvd`) of data set files with their time values.
///
/// Each file is written under a temporary name in its folder and renamed into place.
///
/// ```cpp
/// VtkPolyData set{&positions, {&u, &rho, &id}};
/// writeVtp("VTK/fluid/fluid_0.1.vtp", set);
/// writeLegacyVtk("VTK/fluid/fluid_0.1.vtk", set, "fluid t = 0.1");
/// writePvd("VTK/fluid.pvd", {{0.1, "fluid/fluid_0.1.vtp"}});
/// ```
void writeVtp(const std::filesystem::path& file, const VtkPolyData& data);
/// `title` is the legacy header's second line (at most 255 characters, one line).
void writeLegacyVtk(const std::filesystem::path& file,
                    const VtkPolyData& data,
                    std::string_view title);

/// One data set of a `.pvd` series.
struct PvdEntry {
    double time;       ///< s
    std::string file;  ///< relative to the .pvd file's folder
};
/// Writes the series in the order given (ParaView sorts by timestep itself).
void writePvd(const std::filesystem::path& file, const std::vector<PvdEntry>& entries);

}  // namespace spindrift
