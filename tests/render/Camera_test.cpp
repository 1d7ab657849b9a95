#include "render/Camera.h"

#include "core/Error.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace spindrift::render {
namespace {

TEST(Camera, PerspectiveRaysProjectBackToTheirPixel) {
    const Camera cam =
        Camera::perspective({{1, -3, 2}, {0.2f, 0.1f, 0.3f}, {0, 0, 1}}, 50.0f, 640, 360);
    for (float x : {0.0f, 13.5f, 320.0f, 639.9f}) {
        for (float y : {0.0f, 180.0f, 359.0f}) {
            Vec3f o;
            Vec3f d;
            cam.generateRay(x, y, o, d);
            EXPECT_NEAR(d.norm(), 1.0f, 1e-6f);
            float px = 0.0f;
            float py = 0.0f;
            float depth = 0.0f;
            ASSERT_TRUE(cam.project(o + 2.7f * d, px, py, depth));
            EXPECT_NEAR(px, x, 2e-3f);  // float round trip over ~1e3 pixels
            EXPECT_NEAR(py, y, 2e-3f);
        }
    }
}

TEST(Camera, VerticalFieldOfViewSpansTheImageHeight) {
    const float fov = 60.0f;
    const Camera cam = Camera::perspective({{0, 0, 0}, {1, 0, 0}, {0, 0, 1}}, fov, 200, 100);
    Vec3f o;
    Vec3f top;
    Vec3f bottom;
    cam.generateRay(100.0f, 0.0f, o, top);
    cam.generateRay(100.0f, 100.0f, o, bottom);
    const float angle = std::acos(top.dot(bottom)) * 180.0f / std::numbers::pi_v<float>;
    EXPECT_NEAR(angle, fov, 1e-3f);  // float acos near 0.5
    EXPECT_GT(top.z(), 0.0f);        // image top is toward `up`
    Vec3f right;
    cam.generateRay(200.0f, 50.0f, o, right);
    EXPECT_LT(right.y(), 0.0f);  // right = forward x up = x x z = -y
    float px = 0.0f;
    float py = 0.0f;
    float depth = 0.0f;
    EXPECT_FALSE(cam.project({-1, 0, 0}, px, py, depth));  // behind
}

TEST(Camera, OrthographicRaysAreParallelAndSpanTheViewHeight) {
    const Camera cam = Camera::orthographic({{0, 0, 5}, {0, 0, 0}, {0, 1, 0}}, 2.0f, 400, 200);
    Vec3f o1;
    Vec3f d1;
    Vec3f o2;
    Vec3f d2;
    cam.generateRay(0.0f, 0.0f, o1, d1);
    cam.generateRay(400.0f, 200.0f, o2, d2);
    EXPECT_TRUE(d1.isApprox(Vec3f(0, 0, -1)));
    EXPECT_TRUE(d2.isApprox(d1));
    EXPECT_NEAR(o1.y(), 1.0f, 1e-6f);
    EXPECT_NEAR(o2.y(), -1.0f, 1e-6f);
    EXPECT_NEAR(o2.x() - o1.x(), 4.0f, 1e-6f);  // 2 m tall at 2:1 is 4 m wide
    EXPECT_NEAR(cam.pixelsPerMetre(123.0f), 100.0f, 1e-4f);
}

TEST(Camera, SixteenRaysAtOnceMatchOneByOne) {
    for (const Camera& cam :
         {Camera::perspective({{1, -3, 2}, {0.2f, 0.1f, 0.3f}, {0, 0, 1}}, 50.0f, 640, 360),
          Camera::orthographic({{0, 0, 5}, {0, 0, 0}, {0, 1, 0}}, 3.0f, 640, 360)}) {
        float x[16];
        float y[16];
        for (int i = 0; i < 16; ++i) {
            x[i] = 40.0f * float(i) + 0.37f;
            y[i] = 359.0f - 22.5f * float(i);
        }
        float ox[16], oy[16], oz[16], dx[16], dy[16], dz[16];
        float* const origin[3] = {ox, oy, oz};
        float* const direction[3] = {dx, dy, dz};
        cam.generateRays16(x, y, origin, direction);
        for (int i = 0; i < 16; ++i) {
            Vec3f o;
            Vec3f d;
            cam.generateRay(x[i], y[i], o, d);
            // The same arithmetic; only the compiler's fused multiply-adds may round apart.
            EXPECT_NEAR(ox[i], o.x(), 1e-6f);
            EXPECT_NEAR(oy[i], o.y(), 1e-6f);
            EXPECT_NEAR(oz[i], o.z(), 1e-6f);
            EXPECT_NEAR(dx[i], d.x(), 1e-6f);
            EXPECT_NEAR(dy[i], d.y(), 1e-6f);
            EXPECT_NEAR(dz[i], d.z(), 1e-6f);
        }
    }
}

TEST(Camera, RejectsDegenerateSettings) {
    EXPECT_THROW(Camera::perspective({{0, 0, 0}, {0, 0, 0}, {0, 0, 1}}, 40, 10, 10), Error);
    EXPECT_THROW(Camera::perspective({{0, 0, 0}, {0, 0, 1}, {0, 0, 1}}, 40, 10, 10), Error);
    EXPECT_THROW(Camera::perspective({{0, 0, 0}, {1, 0, 0}, {0, 0, 1}}, 180, 10, 10), Error);
    EXPECT_THROW(Camera::orthographic({{0, 0, 0}, {1, 0, 0}, {0, 0, 1}}, 1, 0, 10), Error);
}

}  // namespace
}  // namespace spindrift::render
