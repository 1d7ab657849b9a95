#include "surface/VdbWriter.h"

#include "core/Error.h"
#include "geometry/OpenVdb.h"

#include <openvdb/io/File.h>
#include <openvdb/openvdb.h>
#include <openvdb/tools/SignedFloodFill.h>

#include <algorithm>
#include <cmath>
#include <system_error>

namespace spindrift::surface {

namespace {

void addMetadata(openvdb::MetaMap& m, const VdbMetadata& meta) {
    for (const auto& [k, v] : meta.strings) {
        m.insertMeta(k, openvdb::StringMetadata(v));
    }
    for (const auto& [k, v] : meta.numbers) {
        m.insertMeta(k, openvdb::DoubleMetadata(v));
    }
}

}  // namespace

void VdbWriter::write(const std::filesystem::path& file,
                      const NarrowBandGrid& band,
                      const VdbMetadata& metadata,
                      double bandWidthVoxels) {
    vdb::initialize();
    const double c = band.cellSize();
    const int K = band.blockCells();
    const int n = K + 1;
    const Vec3d origin = band.particles().origin();
    const ScalarField& field = band.field();

    auto transform = openvdb::math::Transform::createLinearTransform(c);
    transform->postTranslate(openvdb::Vec3d(origin.x(), origin.y(), origin.z()));
    const float background = static_cast<float>(bandWidthVoxels * c);

    auto surface = openvdb::FloatGrid::create(background);
    surface->setTransform(transform);
    surface->setName("surface");
    surface->setGridClass(openvdb::GRID_LEVEL_SET);
    auto density = openvdb::FloatGrid::create(0.0f);
    density->setTransform(transform->copy());
    density->setName("density");
    density->setGridClass(openvdb::GRID_FOG_VOLUME);

    auto sAcc = surface->getAccessor();
    auto dAcc = density->getAccessor();
    const float invC = static_cast<float>(1.0 / c);
    for (std::size_t r = 0; r < band.refinedCount(); ++r) {
        const float* v = band.values(r);
        const auto& b = band.refinedBlock(r);
        for (int k = 0; k < K; ++k) {
            for (int j = 0; j < K; ++j) {
                for (int i = 0; i < K; ++i) {
                    const int at = (k * n + j) * n + i;
                    const float g = v[at];
                    // Central differences where the block has both neighbours, else forward.
                    auto diff = [&](int idx, int step) {
                        return idx > 0 ? 0.5f * (v[at + step] - v[at - step]) * invC
                                       : (v[at + step] - v[at]) * invC;
                    };
                    const float gx = diff(i, 1), gy = diff(j, n), gz = diff(k, n * n);
                    const float norm = std::sqrt(gx * gx + gy * gy + gz * gz);
                    float phi = norm > 0.0f ? g / norm : (g < 0.0f ? -background : background);
                    phi = std::clamp(phi, -background, background);
                    const openvdb::Coord ijk(b[0] * K + i, b[1] * K + j, b[2] * K + k);
                    if (std::abs(phi) < background) {
                        sAcc.setValue(ijk, phi);
                    } else {
                        // Inactive, but with the sign, so the flood fill sees the inside.
                        sAcc.setValueOff(ijk, phi);
                    }
                    const float f = field.fog(g);
                    if (f > 0.0f) {
                        dAcc.setValue(ijk, f);
                    }
                }
            }
        }
    }
    openvdb::tools::signedFloodFill(surface->tree());

    // The inside blocks: whole 8^3 leaves as active tiles of 1, the rest voxel by voxel.
    const auto& dims = band.blockDims();
    auto insideUnrefined = [&](int bx, int by, int bz) {
        return band.refinedIndex(bx, by, bz) < 0 && band.insideBlock(bx, by, bz);
    };
    const int leaves[3] = {(dims[0] * K + 7) / 8, (dims[1] * K + 7) / 8, (dims[2] * K + 7) / 8};
    for (int lz = 0; lz < leaves[2]; ++lz) {
        for (int ly = 0; ly < leaves[1]; ++ly) {
            for (int lx = 0; lx < leaves[0]; ++lx) {
                const int lo[3] = {lx * 8, ly * 8, lz * 8};
                int inside = 0, total = 0;
                for (int bz = lo[2] / K; bz <= (lo[2] + 7) / K; ++bz) {
                    for (int by = lo[1] / K; by <= (lo[1] + 7) / K; ++by) {
                        for (int bx = lo[0] / K; bx <= (lo[0] + 7) / K; ++bx) {
                            inside += insideUnrefined(bx, by, bz) ? 1 : 0;
                            ++total;
                        }
                    }
                }
                if (inside == 0) {
                    continue;
                }
                if (inside == total) {
                    dAcc.addTile(1, openvdb::Coord(lo[0], lo[1], lo[2]), 1.0f, true);
                    continue;
                }
                for (int z = lo[2]; z < lo[2] + 8; ++z) {
                    for (int y = lo[1]; y < lo[1] + 8; ++y) {
                        for (int x = lo[0]; x < lo[0] + 8; ++x) {
                            if (insideUnrefined(x / K, y / K, z / K)) {
                                dAcc.setValue(openvdb::Coord(x, y, z), 1.0f);
                            }
                        }
                    }
                }
            }
        }
    }
    density->tree().prune();

    for (auto* grid : {surface.get(), density.get()}) {
        addMetadata(*grid, metadata);
        grid->insertMeta("spindrift:field", openvdb::StringMetadata(field.type()));
        grid->insertMeta("spindrift:isoValue", openvdb::DoubleMetadata(field.isoValue()));
        grid->insertMeta("spindrift:cellSize", openvdb::DoubleMetadata(c));
    }
    openvdb::MetaMap fileMeta;
    addMetadata(fileMeta, metadata);
    fileMeta.insertMeta("creator", openvdb::StringMetadata("Spindrift sphSurface"));

    vdb::writeGrids(file, {surface, density}, fileMeta);
}

}  // namespace spindrift::surface
