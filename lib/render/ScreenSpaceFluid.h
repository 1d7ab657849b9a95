#pragma once

#include "render/Camera.h"
#include "render/Environment.h"
#include "render/Image.h"
#include "render/Material.h"

#include <span>
#include <vector>

namespace spindrift::render {

/// Settings of the screen-space preview.
struct ScreenSpaceSettings {
    /// How `smooth` smooths the depth map.
    enum class Smoothing { bilateral, curvatureFlow };

    float radius = 0.01f;  ///< particle radius, m
    Smoothing smoothing = Smoothing::bilateral;
    int smoothingIterations = 3;  ///< bilateral passes, or curvature-flow time steps
    float filterRadius = 0.0f;    ///< filter half-width, pixels; 0: twice the particle's size
    Material water = Material::water(1.333f, Vec3f(1.2f, 0.35f, 0.25f));
};

/// A quick look at a fluid without building a surface: screen-space fluid rendering (van der
/// Laan, Green and Sainz 2009, "Screen space fluid rendering with curvature flow"; Ihmsen et
/// al. 2014, section 7.3).
///
/// 1. `splat`: each particle is drawn as a sphere into a depth map (the nearest sphere front,
///    view-space depth along the camera's forward axis, m) and, additively, into a thickness
///    map (the chord 2 sqrt(r^2 - d^2) through each sphere).
/// 2. `smooth`: the depth map is smoothed with a bilateral filter (Gaussian in pixels, Gaussian
///    in depth with sigma = the particle radius, so that silhouettes stay sharp), run as
///    separable horizontal and vertical passes, `smoothingIterations` times; the thickness
///    with a plain Gaussian. Or by curvature flow (`smoothing curvatureFlow`, the method of
///    van der Laan et al. 2009): each step moves the depth by the mean curvature of the
///    surface it describes, z <- z - lambda C w 2H with 2H = (C E_x + C E_y) / D^(3/2)
///    (their formula for square pixels), D = C^2 z_x^2 + C^2 z_y^2 + C^4 w^2, E_x = z_x D_x / 2 -
///    z_xx D; C is the size of a pixel at unit depth and w = z for a perspective camera (C one
///    pixel's size, w = 1 for an orthographic one). The factor C w makes small slopes diffuse as z
///    += lambda Laplacian(z) in pixels, stable for lambda <= 1/4. Derivatives are zero across a
///    silhouette (an empty pixel or a depth jump over the particle radius), so the fluid's
///    outline never moves. The thickness is left as splatted.
/// 3. `shade`: normals from the smoothed depth (the smaller one-sided difference at each pixel,
///    which keeps silhouettes from smearing), then water: Fresnel (Schlick) between the sky's
///    reflection and the image behind, refracted by an offset along the normal and
///    attenuated by Beer-Lambert over the thickness, plus the sun's highlight; composited over
///    `image` wherever the fluid is in front of `sceneDepth`.
class ScreenSpaceFluid {
public:
    ScreenSpaceFluid(const Camera& camera, const ScreenSpaceSettings& settings);

    /// Splats particle `positions` (m). Clears the maps first.
    void splat(std::span<const Vec3f> positions);
    void smooth();
    /// Composites the fluid over `image` (linear RGB; alpha set to 1 where fluid is drawn).
    /// `sceneDepth` (#pixels, distance along each camera ray, m; +inf: nothing) hides fluid
    /// behind geometry; empty: nothing hides it.
    void shade(Image& image, const std::vector<float>& sceneDepth, const Environment& env) const;

    /// #pixels view-space depth of the fluid's front (m), +inf where there is none.
    const std::vector<float>& depth() const { return depth_; }
    /// #pixels fluid thickness along the view (m).
    const std::vector<float>& thickness() const { return thickness_; }

private:
    /// Calls f(x, y, p) for every pixel (x, y), p = y * width + x, rows in parallel.
    template <class PixelFn>
    void forEachPixel(PixelFn&& f) const;
    Vec3f viewPosition(int x, int y, float z) const;
    void smoothBilateral();
    void smoothCurvatureFlow();

    Camera camera_;
    ScreenSpaceSettings settings_;
    int width_;
    int height_;
    std::vector<float> depth_;
    std::vector<float> thickness_;
};

}  // namespace spindrift::render
