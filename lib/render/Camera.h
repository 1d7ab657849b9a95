#pragma once

#include "core/Types.h"

namespace spindrift::render {

/// A pinhole (perspective) or orthographic camera that turns image positions into rays and
/// world points back into image positions.
///
/// Image coordinates are continuous pixels: (0, 0) is the top-left corner of the image,
/// (width, height) the bottom-right, so pixel (i, j) covers [i, i+1) x [j, j+1) and its centre
/// is (i + 0.5, j + 0.5). The camera frame is right-handed: `forward` points from `position`
/// to `lookAt`, `right` = forward x up and the image's vertical axis follows `up` (as in
/// ParaView's and Blender's cameras). Perspective rays start at the camera position with unit
/// directions; orthographic rays are parallel to `forward` and start on the image plane
/// through `position`.
/// Where a camera stands and looks: its position, the point it looks at and the direction
/// that is up in the image (m; `up` need not be orthogonal to the view direction).
struct CameraFrame {
    Vec3f position;
    Vec3f lookAt;
    Vec3f up;
};

class Camera {
public:
    enum class Projection { perspective, orthographic };

    /// Perspective camera. `fovDegrees` is the vertical field of view (0, 180).
    static Camera perspective(const CameraFrame& frame, float fovDegrees, int width, int height);
    /// Orthographic camera whose image spans `viewHeight` metres vertically (and
    /// viewHeight * width / height horizontally), centred on the line through the position.
    static Camera orthographic(const CameraFrame& frame, float viewHeight, int width, int height);

    /// Ray through image position (x, y) in pixels: origin (m) and unit direction.
    void generateRay(float x, float y, Vec3f& origin, Vec3f& direction) const;
    /// generateRay for 16 image positions at once, in structure-of-arrays form (what a 16-ray
    /// packet holds): `x`, `y` in pixels; origin[c] (m) and direction[c] (unit), c = x, y, z,
    /// each 16 floats of that component. One SIMD pass instead of 16 calls.
    void generateRays16(const float* x,
                        const float* y,
                        float* const origin[3],
                        float* const direction[3]) const;

    /// Image position (x, y) in pixels of world point `p` and its depth along `forward` (m).
    /// Returns false when the point is behind the camera (perspective) or, orthographically,
    /// behind the image plane.
    bool project(const Vec3f& p, float& x, float& y, float& depth) const;

    /// Size in pixels of a length `size` (m) seen face-on at depth `depth` (m).
    float pixelsPerMetre(float depth) const;

    int width() const { return width_; }
    int height() const { return height_; }
    Projection projection() const { return projection_; }
    const Vec3f& position() const { return position_; }
    const Vec3f& forward() const { return forward_; }
    const Vec3f& right() const { return right_; }
    const Vec3f& up() const { return up_; }

private:
    Camera(Projection projection, int width, int height, float halfHeight);
    void setFrame(const CameraFrame& frame);

    Projection projection_ = Projection::perspective;
    Vec3f position_ = Vec3f::Zero();
    Vec3f forward_ = Vec3f::UnitX();
    Vec3f right_ = Vec3f::UnitY();
    Vec3f up_ = Vec3f::UnitZ();
    int width_ = 1;
    int height_ = 1;
    /// Perspective: half-height of the image plane at unit distance (tan(fov/2));
    /// orthographic: half-height of the image in metres.
    float halfHeight_ = 1.0f;
    float halfWidth_ = 1.0f;
};

}  // namespace spindrift::render
