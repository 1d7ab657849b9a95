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

}  // namespace

void Camera::setFrame(const Vec3f& position, const Vec3f& lookAt, const Vec3f& up) {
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

Camera Camera::perspective(const Vec3f& position,
                           const Vec3f& lookAt,
                           const Vec3f& up,
                           float fovDegrees,
                           int width,
                           int height) {
    checkResolution(width, height);
    if (!(fovDegrees > 0.0f && fovDegrees < 180.0f)) {
        throw Error::at({}, "camera/fov",
                        "expected a vertical field of view in (0, 180) degrees, found " +
                            std::to_string(fovDegrees));
    }
    Camera c;
    c.projection_ = Projection::perspective;
    c.setFrame(position, lookAt, up);
    c.width_ = width;
    c.height_ = height;
    c.halfHeight_ = std::tan(0.5f * fovDegrees * std::numbers::pi_v<float> / 180.0f);
    c.halfWidth_ = c.halfHeight_ * float(width) / float(height);
    return c;
}

Camera Camera::orthographic(const Vec3f& position,
                            const Vec3f& lookAt,
                            const Vec3f& up,
                            float viewHeight,
                            int width,
                            int height) {
    checkResolution(width, height);
    if (!(viewHeight > 0.0f)) {
        throw Error::at({}, "camera/height",
                        "expected a positive orthographic view height (m), found " +
                            std::to_string(viewHeight));
    }
    Camera c;
    c.projection_ = Projection::orthographic;
    c.setFrame(position, lookAt, up);
    c.width_ = width;
    c.height_ = height;
    c.halfHeight_ = 0.5f * viewHeight;
    c.halfWidth_ = c.halfHeight_ * float(width) / float(height);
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
                            float* ox,
                            float* oy,
                            float* oz,
                            float* dx,
                            float* dy,
                            float* dz) const {
    // The arithmetic of generateRay, lane by lane, in loops the compiler vectorises; the square
    // roots go in a loop of their own (std::sqrt's errno path keeps a loop scalar).
    constexpr int n = 16;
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
