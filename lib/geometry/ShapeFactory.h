#pragma once

#include "core/Dictionary.h"
#include "core/Registry.h"
#include "geometry/Shape.h"

#include <Eigen/Core>

#include <cstdint>
#include <filesystem>
#include <memory>

namespace spindrift::geometry {

/// What a shape needs besides its own dictionary.
struct ShapeContext {
    std::filesystem::path caseDir = ".";  ///< mesh `file`s are relative to it
    double voxelSize = 0.01;              ///< default mesh distance-grid voxel (m)
    double bandWidth = 0.05;              ///< default mesh distance band each side (m)
    std::uint64_t seed = 1;               ///< Poisson disk sampling of meshes
    /// A wall's shape (an open mesh is then a warning; in a fluid region, an error).
    bool wall = false;
    /// Where warnings found while building go, to be logged by the caller; none: dropped.
    std::vector<std::string>* warnings = nullptr;
};

/// Shape types by keyword (`type box;`), filled by registerShapes() in Register.cpp.
using ShapeRegistry = Registry<Shape, const ShapeContext&>;
const ShapeRegistry& shapes();
void registerShapes(ShapeRegistry& registry);

/// Builds the shape a dictionary describes: `type` and its parameters, then the keys every
/// shape takes, applied in this order about the world origin:
///
/// key       | meaning                                                    | default
/// ----------|------------------------------------------------------------|--------
/// scale     | factor, or (sx sy sz) for box and mesh                     | 1
/// rotate    | (roll pitch yaw) degrees about x, y, z, or { axis (..); angle deg; } | none
/// translate | offset (m)                                                 | (0 0 0)
/// inverted  | the inside becomes the outside (a tank)                    | false
///
/// ```
/// tank { type box; min (0 0 0); max (4 3 1.5); inverted true; }
/// dam  { type difference; shapes { wall { type box; min (..); max (..); }
///                                  gate { type cylinder; point1 (..); point2 (..); radius 0.1; } }
///                                  }
/// ship { type mesh; file "constant/geometry/ship.stl"; scale 0.01; rotate (0 0 90); }
/// ```
/// Errors name the entry: `sampleDict:12: boundaries/tank/max: expected ...`. Unread keys of
/// `dict` are an error unless `reportUnused` is false (the caller reads more keys after).
std::unique_ptr<Shape> makeShape(const Dictionary& dict,
                                 const ShapeContext& context,
                                 bool reportUnused = true);

/// A rotation matrix from a `rotate` entry (see makeShape).
Eigen::Matrix3d readRotation(const Dictionary& dict, const std::string& key);

}  // namespace spindrift::geometry
