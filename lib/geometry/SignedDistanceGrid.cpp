#include "geometry/SignedDistanceGrid.h"

#include "core/Error.h"
#include "core/Parallel.h"
#include "geometry/OpenVdb.h"
#include "geometry/Shape.h"

#include <openvdb/openvdb.h>
#include <openvdb/tools/Interpolation.h>
#include <openvdb/tools/MeshToVolume.h>
#include <openvdb/tools/SignedFloodFill.h>
#include <openvdb/tools/VolumeToMesh.h>

#include <cmath>
#include <mutex>

namespace spindrift::geometry {

struct SignedDistanceGrid::Impl {
    openvdb::FloatGrid::Ptr grid;
    double exteriorWidth = 0;
    double interiorWidth = 0;
};

namespace {

using ConstAccessor = openvdb::tree::ValueAccessor<const openvdb::FloatTree, false>;

/// The triangles of a TriangleMesh in grid index space, for meshToVolume.
class MeshAdapter {
public:
    MeshAdapter(const TriangleMesh& mesh, const openvdb::math::Transform& xform) : mesh_(mesh) {
        points_.reserve(mesh.vertices.size());
        for (const Vec3f& v : mesh.vertices) {
            points_.push_back(xform.worldToIndex(openvdb::Vec3d(v.x(), v.y(), v.z())));
        }
    }
    std::size_t polygonCount() const { return mesh_.triangles.size(); }
    std::size_t pointCount() const { return points_.size(); }
    std::size_t vertexCount(std::size_t) const { return 3; }
    void getIndexSpacePoint(std::size_t n, std::size_t v, openvdb::Vec3d& pos) const {
        pos = points_[mesh_.triangles[n][v]];
    }

private:
    const TriangleMesh& mesh_;
    std::vector<openvdb::Vec3d> points_;
};

double sampleAt(const ConstAccessor& acc, const openvdb::math::Transform& xform, const Vec3d& p) {
    const openvdb::Vec3d ijk = xform.worldToIndex(openvdb::Vec3d(p.x(), p.y(), p.z()));
    return openvdb::tools::BoxSampler::sample(acc, ijk);
}

}  // namespace

SignedDistanceGrid::SignedDistanceGrid() = default;
SignedDistanceGrid::~SignedDistanceGrid() = default;
SignedDistanceGrid::SignedDistanceGrid(const SignedDistanceGrid&) = default;
SignedDistanceGrid& SignedDistanceGrid::operator=(const SignedDistanceGrid&) = default;
SignedDistanceGrid::SignedDistanceGrid(std::shared_ptr<const Impl> impl) : impl_(std::move(impl)) {}

SignedDistanceGrid SignedDistanceGrid::fromMesh(const TriangleMesh& mesh,
                                                double voxelSize,
                                                double exteriorWidth,
                                                double interiorWidth) {
    vdb::initialize();
    if (!(voxelSize > 0)) {
        throw Error("signed distance: voxel size must be positive, found " +
                    std::to_string(voxelSize));
    }
    auto xform = openvdb::math::Transform::createLinearTransform(voxelSize);
    MeshAdapter adapter(mesh, *xform);
    const auto exVoxels = static_cast<float>(std::max(1.0, exteriorWidth / voxelSize));
    const auto inVoxels = static_cast<float>(std::max(1.0, interiorWidth / voxelSize));
    auto impl = std::make_shared<Impl>();
    impl->grid =
        openvdb::tools::meshToVolume<openvdb::FloatGrid>(adapter, *xform, exVoxels, inVoxels);
    impl->grid->setGridClass(openvdb::GRID_LEVEL_SET);
    impl->exteriorWidth = exVoxels * voxelSize;
    impl->interiorWidth = inVoxels * voxelSize;
    return SignedDistanceGrid(std::move(impl));
}

SignedDistanceGrid SignedDistanceGrid::fromShape(const Shape& shape,
                                                 double voxelSize,
                                                 double halfWidth,
                                                 const BoundingBox& region) {
    vdb::initialize();
    if (!(voxelSize > 0) || !(halfWidth > 0)) {
        throw Error("signed distance: voxel size and band width must be positive");
    }
    BoundingBox box = region;
    const BoundingBox sb = shape.bounds().padded(halfWidth);
    box.lo = box.lo.cwiseMax(sb.lo);
    box.hi = box.hi.cwiseMin(sb.hi);
    if (box.empty() || !box.lo.allFinite() || !box.hi.allFinite()) {
        throw Error("signed distance: the region to rasterise is empty or unbounded");
    }
    auto impl = std::make_shared<Impl>();
    impl->grid = openvdb::FloatGrid::create(static_cast<float>(halfWidth));
    impl->grid->setTransform(openvdb::math::Transform::createLinearTransform(voxelSize));
    impl->grid->setGridClass(openvdb::GRID_LEVEL_SET);
    impl->exteriorWidth = impl->interiorWidth = halfWidth;

    // Leaf-sized blocks: a signed distance is 1-Lipschitz, so a block whose centre is further
    // from the surface than the band plus its half diagonal holds no band voxel.
    constexpr int block = 8;
    const Eigen::Vector3i lo = (box.lo / voxelSize).array().floor().cast<int>();
    const Eigen::Vector3i hi = (box.hi / voxelSize).array().ceil().cast<int>();
    const Eigen::Vector3i nb = ((hi - lo).array() / block + 1).matrix();
    const std::int64_t blocks = static_cast<std::int64_t>(nb.x()) * nb.y() * nb.z();
    const double halfDiagonal = 0.5 * std::sqrt(3.0) * block * voxelSize;
    std::vector<std::vector<std::pair<openvdb::Coord, float>>> found(
        static_cast<std::size_t>(blocks));
    parallelForDynamic(
        0, blocks,
        [&](std::int64_t b) {
            const int bx = static_cast<int>(b % nb.x());
            const int by = static_cast<int>((b / nb.x()) % nb.y());
            const int bz = static_cast<int>(b / (static_cast<std::int64_t>(nb.x()) * nb.y()));
            const Eigen::Vector3i origin = lo + block * Eigen::Vector3i(bx, by, bz);
            const Vec3d centre =
                (origin.cast<double>().array() + 0.5 * (block - 1)).matrix() * voxelSize;
            if (std::abs(shape.signedDistance(centre)) > halfWidth + halfDiagonal) {
                return;
            }
            auto& out = found[static_cast<std::size_t>(b)];
            for (int k = 0; k < block; ++k) {
                for (int j = 0; j < block; ++j) {
                    for (int i = 0; i < block; ++i) {
                        const Eigen::Vector3i c = origin + Eigen::Vector3i(i, j, k);
                        if ((c.array() > hi.array()).any()) {
                            continue;
                        }
                        const double d = shape.signedDistance(c.cast<double>() * voxelSize);
                        if (std::abs(d) < halfWidth) {
                            out.emplace_back(openvdb::Coord(c.x(), c.y(), c.z()),
                                             static_cast<float>(d));
                        }
                    }
                }
            }
        },
        16);
    auto acc = impl->grid->getAccessor();
    for (const auto& list : found) {
        for (const auto& [c, d] : list) {
            acc.setValue(c, d);
        }
    }
    openvdb::tools::signedFloodFill(impl->grid->tree());
    return SignedDistanceGrid(std::move(impl));
}

SignedDistanceGrid SignedDistanceGrid::read(const std::filesystem::path& file,
                                            const std::string& gridName) {
    vdb::initialize();
    try {
        openvdb::io::File in(file.string());
        in.open();
        openvdb::GridBase::Ptr base = in.readGrid(gridName);
        in.close();
        auto grid = openvdb::gridPtrCast<openvdb::FloatGrid>(base);
        if (!grid) {
            throw Error::at({file.string(), 0}, gridName, "expected a float grid");
        }
        return fromOpenvdb(grid);
    } catch (const openvdb::Exception& e) {
        throw Error::at({file.string(), 0}, gridName, std::string("cannot read grid: ") + e.what());
    }
}

double SignedDistanceGrid::value(const Vec3d& p) const {
    ConstAccessor acc(impl_->grid->constTree());
    return sampleAt(acc, impl_->grid->constTransform(), p);
}

void SignedDistanceGrid::values(const std::vector<Vec3d>& points, std::vector<double>& out) const {
    out.resize(points.size());
    const auto& xform = impl_->grid->constTransform();
    const auto n = static_cast<std::int64_t>(points.size());
    const std::int64_t chunk = 4096;
    // One accessor per chunk keeps its node cache warm over neighbouring points.
    parallelForDynamic(
        0, (n + chunk - 1) / chunk,
        [&](std::int64_t c) {
            ConstAccessor acc(impl_->grid->constTree());
            const std::int64_t end = std::min(n, (c + 1) * chunk);
            for (std::int64_t i = c * chunk; i < end; ++i) {
                out[static_cast<std::size_t>(i)] =
                    sampleAt(acc, xform, points[static_cast<std::size_t>(i)]);
            }
        },
        1);
}

Vec3d SignedDistanceGrid::gradient(const Vec3d& p) const {
    ConstAccessor acc(impl_->grid->constTree());
    const auto& xform = impl_->grid->constTransform();
    const double h = 0.5 * voxelSize();
    Vec3d g;
    for (int a = 0; a < 3; ++a) {
        Vec3d e = Vec3d::Zero();
        e[a] = h;
        g[a] = (sampleAt(acc, xform, p + e) - sampleAt(acc, xform, p - e)) / (2 * h);
    }
    return g;
}

double SignedDistanceGrid::voxelSize() const {
    return impl_->grid->voxelSize()[0];
}
double SignedDistanceGrid::exteriorWidth() const {
    return impl_->exteriorWidth;
}
double SignedDistanceGrid::interiorWidth() const {
    return impl_->interiorWidth;
}
std::size_t SignedDistanceGrid::activeVoxelCount() const {
    return impl_->grid->activeVoxelCount();
}

BoundingBox SignedDistanceGrid::activeBounds() const {
    const openvdb::CoordBBox b = impl_->grid->evalActiveVoxelBoundingBox();
    if (b.empty()) {
        return {};
    }
    const auto lo = impl_->grid->indexToWorld(b.min());
    const auto hi = impl_->grid->indexToWorld(b.max());
    return {Vec3d(lo.x(), lo.y(), lo.z()), Vec3d(hi.x(), hi.y(), hi.z())};
}

TriangleMesh SignedDistanceGrid::isoSurface(double isovalue, double adaptivity) const {
    std::vector<openvdb::Vec3s> points;
    std::vector<openvdb::Vec3I> triangles;
    std::vector<openvdb::Vec4I> quads;
    openvdb::tools::volumeToMesh(*impl_->grid, points, triangles, quads, isovalue, adaptivity);
    TriangleMesh mesh;
    mesh.vertices.reserve(points.size());
    for (const auto& p : points) {
        mesh.vertices.emplace_back(p.x(), p.y(), p.z());
    }
    for (const auto& t : triangles) {
        mesh.triangles.push_back(
            {static_cast<int>(t[0]), static_cast<int>(t[1]), static_cast<int>(t[2])});
    }
    for (const auto& q : quads) {
        mesh.triangles.push_back(
            {static_cast<int>(q[0]), static_cast<int>(q[1]), static_cast<int>(q[2])});
        mesh.triangles.push_back(
            {static_cast<int>(q[0]), static_cast<int>(q[2]), static_cast<int>(q[3])});
    }
    // volumeToMesh winds level-set polygons clockwise seen from outside; make them outward.
    if (mesh.volume() < 0) {
        mesh.flip();
    }
    return mesh;
}

void SignedDistanceGrid::write(const std::filesystem::path& file,
                               const std::string& gridName) const {
    openvdb::FloatGrid::Ptr copy = impl_->grid->deepCopy();
    copy->setName(gridName);
    copy->setGridClass(openvdb::GRID_LEVEL_SET);
    copy->insertMeta("creator", openvdb::StringMetadata("Spindrift"));
    vdb::writeGrids(file, {copy});
}

openvdb::FloatGrid::ConstPtr openvdbGrid(const SignedDistanceGrid& grid) {
    if (!grid.valid()) {
        return nullptr;
    }
    return grid.impl()->grid;
}

SignedDistanceGrid fromOpenvdb(openvdb::FloatGrid::Ptr grid) {
    vdb::initialize();
    auto impl = std::make_shared<SignedDistanceGrid::Impl>();
    impl->exteriorWidth = impl->interiorWidth = grid->background();
    impl->grid = std::move(grid);
    return SignedDistanceGrid(std::move(impl));
}

}  // namespace spindrift::geometry
