#include "render/Camera.h"

#include "core/Error.h"

#include <Eigen/Geometry>

#include <cmath>
#include <numbers>
#include <string>

namespace spindrift::render {

namespace {

void checkResolution(int width, int height) {
    if (width < 1 || height < 1) {
        throw Error::at({}, "camera/resolution",
                        "expected positive width and height, found (" + std::to_string(width) +
                            " " + std::to_string(height) + ")");
    }
}

/// Throws the error of camera setting `key`, whose value `found` is not `expected`.
[[noreturn]] void rejectSetting(const char* key, const char* expected, float found) {
    throw Error::at({}, key,
                    std::string("expected ") + expected + ", found " + std::to_string(found));
}

}  // namespace

Camera::Camera(Projection projection, int width, int height, float halfHeight)
    : projection_(projection)
    , width_(width)
    , height_(height)
    , halfHeight_(halfHeight)
    , halfWidth_(halfHeight * float(width) / float(height)) {}

void Camera::setFrame(const CameraFrame& frame) {
    const Vec3f& position = frame.position;
    const Vec3f& lookAt = frame.lookAt;
    const Vec3f& up = frame.up;
    const Vec3f forward = lookAt - position;
    if (forward.norm() <= 0.0f) {
        throw Error::at({}, "camera/lookAt", "expected a point other than the camera position");
    }
    forward_ = forward.normalized();
    const Vec3f right = forward_.cross(up);
    if (right.norm() <= 1e-6f * up.norm() || up.norm() <= 0.0f) {
        throw Error::at({}, "camera/up", "expected a direction not parallel to the view direction");
    }
    right_ = right.normalized();
    up_ = right_.cross(forward_);
    position_ = position;
}

Camera Camera::perspective(const CameraFrame& frame, float fovDegrees, int width, int height) {
    checkResolution(width, height);
    if (!(fovDegrees > 0.0f && fovDegrees < 180.0f)) {
        rejectSetting("camera/fov", "a vertical field of view in (0, 180) degrees", fovDegrees);
    }
    Camera c(Projection::perspective, width, height,
             std::tan(0.5f * fovDegrees * std::numbers::pi_v<float> / 180.0f));
    c.setFrame(frame);
    return c;
}

Camera Camera::orthographic(const CameraFrame& frame, float viewHeight, int width, int height) {
    checkResolution(width, height);
    if (!(viewHeight > 0.0f)) {
        rejectSetting("camera/height", "a positive orthographic view height (m)", viewHeight);
    }
    Camera c(Projection::orthographic, width, height, 0.5f * viewHeight);
    c.setFrame(frame);
    return c;
}

void Camera::generateRay(float x, float y, Vec3f& origin, Vec3f& direction) const {
    // Screen coordinates in [-1, 1], y up.
    const float sx = 2.0f * x / float(width_) - 1.0f;
    const float sy = 1.0f - 2.0f * y / float(height_);
    if (projection_ == Projection::perspective) {
        origin = position_;
        direction = (forward_ + (sx * halfWidth_) * right_ + (sy * halfHeight_) * up_).normalized();
    } else {
        origin = position_ + (sx * halfWidth_) * right_ + (sy * halfHeight_) * up_;
        direction = forward_;
    }
}

void Camera::generateRays16(const float* x,
                            const float* y,
                            float* const origin[3],
                            float* const direction[3]) const {
    // The arithmetic of generateRay, lane by lane, in loops the compiler vectorises; the square
    // roots go in a loop of their own (std::sqrt's errno path keeps a loop scalar).
    constexpr int n = 16;
    float* ox = origin[0];
    float* oy = origin[1];
    float* oz = origin[2];
    float* dx = direction[0];
    float* dy = direction[1];
    float* dz = direction[2];
    const float w = float(width_);
    const float h = float(height_);
    float a[n];
    float b[n];
    for (int i = 0; i < n; ++i) {
        a[i] = (2.0f * x[i] / w - 1.0f) * halfWidth_;
        b[i] = (1.0f - 2.0f * y[i] / h) * halfHeight_;
    }
    if (projection_ == Projection::perspective) {
        float len[n];
        for (int i = 0; i < n; ++i) {
            dx[i] = forward_.x() + a[i] * right_.x() + b[i] * up_.x();
            dy[i] = forward_.y() + a[i] * right_.y() + b[i] * up_.y();
            dz[i] = forward_.z() + a[i] * right_.z() + b[i] * up_.z();
            len[i] = dx[i] * dx[i] + dy[i] * dy[i] + dz[i] * dz[i];
            ox[i] = position_.x();
            oy[i] = position_.y();
            oz[i] = position_.z();
        }
        for (int i = 0; i < n; ++i) {
            len[i] = std::sqrt(len[i]);
        }
        for (int i = 0; i < n; ++i) {
            dx[i] /= len[i];
            dy[i] /= len[i];
            dz[i] /= len[i];
        }
    } else {
        for (int i = 0; i < n; ++i) {
            ox[i] = position_.x() + a[i] * right_.x() + b[i] * up_.x();
            oy[i] = position_.y() + a[i] * right_.y() + b[i] * up_.y();
            oz[i] = position_.z() + a[i] * right_.z() + b[i] * up_.z();
            dx[i] = forward_.x();
            dy[i] = forward_.y();
            dz[i] = forward_.z();
        }
    }
}

bool Camera::project(const Vec3f& p, float& x, float& y, float& depth) const {
    const Vec3f d = p - position_;
    depth = d.dot(forward_);
    float sx = d.dot(right_);
    float sy = d.dot(up_);
    if (projection_ == Projection::perspective) {
        if (depth <= 0.0f) {
            return false;
        }
        sx /= depth;
        sy /= depth;
    } else if (depth < 0.0f) {
        return false;
    }
    x = (sx / halfWidth_ + 1.0f) * 0.5f * float(width_);
    y = (1.0f - sy / halfHeight_) * 0.5f * float(height_);
    return true;
}

float Camera::pixelsPerMetre(float depth) const {
    const float h = projection_ == Projection::perspective ? halfHeight_ * depth : halfHeight_;
    return 0.5f * float(height_) / h;
}

}  // namespace spindrift::render
