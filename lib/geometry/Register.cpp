#include "core/Error.h"
#include "core/FormatNumber.h"
#include "core/MemoryBudget.h"
#include "geometry/Box.h"
#include "geometry/CsgShape.h"
#include "geometry/Cylinder.h"
#include "geometry/HalfSpace.h"
#include "geometry/InvertedShape.h"
#include "geometry/MeshHoles.h"
#include "geometry/MeshShape.h"
#include "geometry/ShapeFactory.h"
#include "geometry/Sphere.h"
#include "geometry/TransformedShape.h"

#include <Eigen/Geometry>

#include <cmath>
#include <numbers>
#include <sstream>

namespace spindrift::geometry {

namespace {

bool positive(double x) {
    return x > 0;
}

/// `scale` as three factors; a scalar is uniform.
Vec3d readScale(const Dictionary& d) {
    if (!d.found("scale")) {
        return Vec3d::Ones();
    }
    const auto& tokens = d.tokens("scale");
    Vec3d s;
    if (tokens.size() == 1) {
        s = Vec3d::Constant(d.get<double>("scale"));
    } else {
        s = d.get<Vec3d>("scale");
    }
    if (!(s.array() > 0).all()) {
        throw Error::at(d.location("scale"), d.scopedKey("scale"),
                        "expected positive scale factors, found " + joinTokens(tokens));
    }
    return s;
}

std::unique_ptr<Shape> makeCsg(const Dictionary& d,
                               const ShapeContext& ctx,
                               CsgShape::Operation op) {
    const Dictionary& list = d.subDict("shapes");
    std::vector<std::unique_ptr<Shape>> operands;
    for (const std::string& key : list.keys()) {
        if (!list.isDict(key)) {
            throw Error::at(list.location(key), list.scopedKey(key),
                            "expected a shape dictionary { type ...; }");
        }
        operands.push_back(makeShape(list.subDict(key), ctx));
    }
    if (operands.size() < 2) {
        throw Error::at(list.location(), list.scope(),
                        "expected at least two shapes, found " + std::to_string(operands.size()));
    }
    return std::make_unique<CsgShape>(op, std::move(operands));
}

}  // namespace

Eigen::Matrix3d readRotation(const Dictionary& dict, const std::string& key) {
    constexpr double degree = std::numbers::pi / 180.0;
    if (dict.isDict(key)) {
        const Dictionary& r = dict.subDict(key);
        const Vec3d axis = r.getCheck<Vec3d>(
            "axis", [](const Vec3d& a) { return a.norm() > 0; }, "a non-zero axis");
        const double angle = r.get<double>("angle");
        r.reportUnused();
        return Eigen::AngleAxisd(angle * degree, axis.normalized()).toRotationMatrix();
    }
    // Roll about x, then pitch about y, then yaw about z (fixed axes), as OpenFOAM's
    // surfaceTransformPoints -rollPitchYaw.
    const Vec3d rpy = dict.get<Vec3d>(key) * degree;
    return (Eigen::AngleAxisd(rpy.z(), Vec3d::UnitZ()) *
            Eigen::AngleAxisd(rpy.y(), Vec3d::UnitY()) * Eigen::AngleAxisd(rpy.x(), Vec3d::UnitX()))
        .toRotationMatrix();
}

void registerShapes(ShapeRegistry& r) {
    r.add("box", [](const Dictionary& d, const ShapeContext&) -> std::unique_ptr<Shape> {
        Vec3d lo, hi;
        if (d.found("centre") || d.found("size")) {
            const Vec3d c = d.get<Vec3d>("centre");
            const Vec3d s = d.getCheck<Vec3d>(
                "size", [](const Vec3d& v) { return (v.array() > 0).all(); },
                "positive edge lengths");
            lo = c - 0.5 * s;
            hi = c + 0.5 * s;
        } else {
            lo = d.get<Vec3d>("min");
            hi = d.get<Vec3d>("max");
            if (!(hi.array() > lo.array()).all()) {
                throw Error::at(d.location("max"), d.scopedKey("max"),
                                "expected every component above min's, found max " +
                                    joinTokens(d.tokens("max")) + " and min " +
                                    joinTokens(d.tokens("min")));
            }
        }
        const Vec3d s = readScale(d);
        return std::make_unique<Box>(lo.cwiseProduct(s), hi.cwiseProduct(s));
    });
    r.add("sphere", [](const Dictionary& d, const ShapeContext&) -> std::unique_ptr<Shape> {
        return std::make_unique<Sphere>(
            d.get<Vec3d>("centre"), d.getCheck<double>("radius", positive, "a positive radius"));
    });
    r.add("cylinder", [](const Dictionary& d, const ShapeContext&) -> std::unique_ptr<Shape> {
        const Vec3d p1 = d.get<Vec3d>("point1");
        const Vec3d p2 = d.get<Vec3d>("point2");
        if (!((p2 - p1).norm() > 0)) {
            throw Error::at(
                d.location("point2"), d.scopedKey("point2"),
                "expected a point other than point1, found " + joinTokens(d.tokens("point2")));
        }
        return std::make_unique<Cylinder>(
            p1, p2, d.getCheck<double>("radius", positive, "a positive radius"));
    });
    auto plane = [](const Dictionary& d, const ShapeContext&) -> std::unique_ptr<Shape> {
        const Vec3d n = d.getCheck<Vec3d>(
            "normal", [](const Vec3d& v) { return v.norm() > 0; }, "a non-zero normal");
        return std::make_unique<HalfSpace>(d.get<Vec3d>("point"), n);
    };
    r.add("plane", plane);
    r.add("halfSpace", plane);
    r.add("mesh", [](const Dictionary& d, const ShapeContext& ctx) -> std::unique_ptr<Shape> {
        const std::string name = d.get<std::string>("file");
        std::filesystem::path file = name;
        if (file.is_relative()) {
            file = ctx.caseDir / file;
        }
        TriangleMesh mesh;
        try {
            mesh = TriangleMesh::load(file);
        } catch (const Error& e) {
            throw Error::at(d.location("file"), d.scopedKey("file"), e.what());
        }
        // The whole transform goes into the vertices before voxelising, so that a
        // non-uniform scale stays exact.
        mesh.scale(readScale(d));
        if (d.found("rotate")) {
            mesh.rotate(readRotation(d, "rotate"));
        }
        if (d.found("translate")) {
            mesh.translate(d.get<Vec3d>("translate"));
        }
        const double voxel =
            d.getCheckOrDefault<double>("voxelSize", ctx.voxelSize, positive, "a positive size");
        // The distance grid covers a band each side of the surface: area * 2 band / voxel^3.
        const double voxels = mesh.area() * 2 * ctx.bandWidth / (voxel * voxel * voxel);
        requireMemory({"voxels in the mesh's distance grid (voxel " + formatNumber("%g", voxel) +
                           " m, band " + formatNumber("%g", ctx.bandWidth) + " m, area " +
                           formatNumber("%g", mesh.area()) + " m^2)",
                       voxels, voxels * 16},
                      d.found("voxelSize") ? d.location("voxelSize") : d.location("file"),
                      d.scopedKey(d.found("voxelSize") ? "voxelSize" : "file"),
                      "use a larger voxelSize (by default meshVoxelSize, half the particle "
                      "spacing)");
        if (const MeshHoles holes = findHoles(mesh); !holes.closed()) {
            const std::string what =
                file.string() + ": the mesh is not closed: " + holes.describe();
            if (!ctx.wall) {
                throw Error::at(d.location("file"), d.scopedKey("file"),
                                what +
                                    "; a fluid region must be a closed surface (close it in "
                                    "the modeller)");
            }
            if (ctx.warnings) {
                std::ostringstream voxelText;
                voxelText << voxel;
                ctx.warnings->push_back(
                    d.scopedKey("file") + ": " + what + ": holes narrower than a voxel (" +
                    voxelText.str() +
                    " m) are closed, wider ones let fluid through (close them, unless the wall "
                    "is meant to be a sheet, such as a ramp)");
            }
        }
        return std::make_unique<MeshShape>(std::move(mesh), voxel, ctx.bandWidth, ctx.seed);
    });
    r.add("union", [](const Dictionary& d, const ShapeContext& ctx) {
        return makeCsg(d, ctx, CsgShape::Operation::unite);
    });
    r.add("intersection", [](const Dictionary& d, const ShapeContext& ctx) {
        return makeCsg(d, ctx, CsgShape::Operation::intersect);
    });
    r.add("difference", [](const Dictionary& d, const ShapeContext& ctx) {
        return makeCsg(d, ctx, CsgShape::Operation::subtract);
    });
}

const ShapeRegistry& shapes() {
    static const ShapeRegistry registry = [] {
        ShapeRegistry r;
        registerShapes(r);
        return r;
    }();
    return registry;
}

std::unique_ptr<Shape> makeShape(const Dictionary& d, const ShapeContext& ctx, bool reportUnused) {
    const std::string type = d.get<std::string>("type");
    std::unique_ptr<Shape> shape = shapes().create(d, ctx);
    if (type != "mesh") {
        const Vec3d s = readScale(d);
        const bool uniform = (s.array() == s.x()).all();
        if (!uniform && type != "box") {
            throw Error::at(d.location("scale"), d.scopedKey("scale"),
                            "expected one factor (a " + type + " scales uniformly), found " +
                                joinTokens(d.tokens("scale")));
        }
        const double factor = type == "box" ? 1.0 : s.x();  // a box took its scale already
        const Eigen::Matrix3d rotation =
            d.found("rotate") ? readRotation(d, "rotate") : Eigen::Matrix3d::Identity();
        const Vec3d translation = d.getOrDefault<Vec3d>("translate", Vec3d::Zero());
        if (factor != 1.0 || !rotation.isIdentity(0.0) || !translation.isZero(0.0)) {
            shape =
                std::make_unique<TransformedShape>(std::move(shape), rotation, translation, factor);
        }
    }
    if (d.getOrDefault<bool>("inverted", false)) {
        shape = std::make_unique<InvertedShape>(std::move(shape));
    }
    if (reportUnused) {
        d.reportUnused();
    }
    return shape;
}

}  // namespace spindrift::geometry
