#include "surface/MeshSmoothing.h"

#include "core/Dictionary.h"
#include "core/Parallel.h"

#include <algorithm>
#include <cstdint>
#include <vector>

namespace spindrift::surface {

MeshSmoothing::Settings MeshSmoothing::read(const Dictionary& d) {
    Settings s;
    s.type = d.getChoiceOrDefault<Type>(
        "type", Type::none,
        {{"none", Type::none}, {"laplacian", Type::laplacian}, {"taubin", Type::taubin}});
    s.iterations = d.getCheckOrDefault<int>(
        "iterations", s.iterations, [](int v) { return v >= 0; }, "a count >= 0");
    s.lambda = d.getCheckOrDefault<double>(
        "lambda", s.lambda, [](double v) { return v > 0 && v <= 1; }, "a number in (0, 1]");
    const double lambda = s.lambda;
    s.mu = d.getCheckOrDefault<double>(
        "mu", s.mu, [lambda](double v) { return v < -lambda; }, "a number below -lambda");
    return s;
}

void MeshSmoothing::apply(geometry::TriangleMesh& mesh, const Settings& settings) {
    if (settings.type == Type::none || settings.iterations == 0 || mesh.triangles.empty()) {
        return;
    }
    const std::size_t nv = mesh.vertices.size();
    // Vertex adjacency (CSR) from the triangles' edges, each neighbour once; an edge seen in
    // one direction only marks its ends as boundary.
    std::vector<std::uint64_t> directed;
    directed.reserve(mesh.triangles.size() * 6);
    for (const auto& t : mesh.triangles) {
        for (int e = 0; e < 3; ++e) {
            const std::uint64_t a = static_cast<std::uint32_t>(t[e]);
            const std::uint64_t b = static_cast<std::uint32_t>(t[(e + 1) % 3]);
            directed.push_back(a << 32 | b);
        }
    }
    std::sort(directed.begin(), directed.end());
    std::vector<std::uint8_t> boundary(nv, 0);
    std::vector<std::uint64_t> undirected;
    undirected.reserve(directed.size() * 2);
    for (const std::uint64_t e : directed) {
        const std::uint64_t a = e >> 32, b = e & 0xffffffffu;
        if (!std::binary_search(directed.begin(), directed.end(), b << 32 | a)) {
            boundary[a] = boundary[b] = 1;
        }
        undirected.push_back(a << 32 | b);
        undirected.push_back(b << 32 | a);
    }
    std::sort(undirected.begin(), undirected.end());
    undirected.erase(std::unique(undirected.begin(), undirected.end()), undirected.end());
    std::vector<std::int64_t> start(nv + 1, 0);
    std::vector<std::int32_t> nbr(undirected.size());
    for (std::size_t k = 0; k < undirected.size(); ++k) {
        ++start[(undirected[k] >> 32) + 1];
        nbr[k] = static_cast<std::int32_t>(undirected[k] & 0xffffffffu);
    }
    for (std::size_t v = 0; v < nv; ++v) {
        start[v + 1] += start[v];
    }

    std::vector<Vec3f> next(nv);
    auto step = [&](float factor) {
        parallelFor(0, static_cast<std::int64_t>(nv), [&](std::int64_t v) {
            const std::int64_t b = start[v], e = start[v + 1];
            if (boundary[v] || b == e) {
                next[v] = mesh.vertices[v];
                return;
            }
            Vec3f mean = Vec3f::Zero();
            for (std::int64_t k = b; k < e; ++k) {
                mean += mesh.vertices[nbr[k]];
            }
            mean /= static_cast<float>(e - b);
            next[v] = mesh.vertices[v] + factor * (mean - mesh.vertices[v]);
        });
        mesh.vertices.swap(next);
    };
    for (int it = 0; it < settings.iterations; ++it) {
        step(static_cast<float>(settings.lambda));
        if (settings.type == Type::taubin) {
            step(static_cast<float>(settings.mu));
        }
    }
}

}  // namespace spindrift::surface
