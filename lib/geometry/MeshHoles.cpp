#include "geometry/MeshHoles.h"

#include <algorithm>
#include <cstdint>
#include <numeric>
#include <sstream>
#include <unordered_map>

namespace spindrift::geometry {

namespace {

// Union-find over vertex indices, for chaining boundary edges into holes.
class VertexSets {
public:
    explicit VertexSets(std::size_t n) : parent_(n) {
        std::iota(parent_.begin(), parent_.end(), 0);
    }
    std::size_t find(std::size_t v) {
        while (parent_[v] != v) {
            parent_[v] = parent_[parent_[v]];
            v = parent_[v];
        }
        return v;
    }
    void unite(std::size_t a, std::size_t b) { parent_[find(a)] = find(b); }

private:
    std::vector<std::size_t> parent_;
};

}  // namespace

MeshHoles findHoles(const TriangleMesh& mesh) {
    // Undirected edge (low, high) -> number of triangles using it.
    std::unordered_map<std::uint64_t, int> uses;
    uses.reserve(mesh.triangles.size() * 3);
    for (const auto& t : mesh.triangles) {
        for (int k = 0; k < 3; ++k) {
            const auto a = static_cast<std::uint32_t>(std::min(t[k], t[(k + 1) % 3]));
            const auto b = static_cast<std::uint32_t>(std::max(t[k], t[(k + 1) % 3]));
            ++uses[(static_cast<std::uint64_t>(a) << 32) | b];
        }
    }
    MeshHoles out;
    VertexSets sets(mesh.vertices.size());
    std::vector<std::pair<std::size_t, std::size_t>> boundary;
    for (const auto& [edge, count] : uses) {
        if (count == 1) {
            const auto a = static_cast<std::size_t>(edge >> 32);
            const auto b = static_cast<std::size_t>(edge & 0xffffffffu);
            boundary.emplace_back(a, b);
            sets.unite(a, b);
        } else if (count > 2) {
            ++out.nonManifoldEdges;
        }
    }
    out.boundaryEdges = boundary.size();
    struct Accumulator {
        std::size_t edges = 0;
        std::size_t vertices = 0;
        Vec3d sum = Vec3d::Zero();
        BoundingBox box;
    };
    std::unordered_map<std::size_t, Accumulator> byRoot;
    std::vector<char> counted(mesh.vertices.size(), 0);
    for (const auto& [a, b] : boundary) {
        Accumulator& acc = byRoot[sets.find(a)];
        ++acc.edges;
        for (std::size_t v : {a, b}) {
            if (!counted[v]) {
                counted[v] = 1;
                ++acc.vertices;
                acc.sum += mesh.vertices[v].cast<double>();
                acc.box.extend(mesh.vertices[v].cast<double>());
            }
        }
    }
    for (const auto& [root, acc] : byRoot) {
        MeshHoles::Hole h;
        h.edges = acc.edges;
        h.centre = acc.sum / static_cast<double>(acc.vertices);
        h.span = (acc.box.hi - acc.box.lo).maxCoeff();
        out.holes.push_back(h);
    }
    std::sort(out.holes.begin(), out.holes.end(), [](const auto& x, const auto& y) {
        return x.span != y.span ? x.span > y.span : x.edges > y.edges;
    });
    return out;
}

std::string MeshHoles::describe() const {
    std::ostringstream s;
    if (!holes.empty()) {
        const Hole& h = holes.front();
        s << holes.size() << (holes.size() == 1 ? " hole (" : " holes (") << boundaryEdges
          << " boundary edges), the largest " << h.span << " m across around (" << h.centre.x()
          << ' ' << h.centre.y() << ' ' << h.centre.z() << ')';
    }
    if (nonManifoldEdges > 0) {
        s << (holes.empty() ? "" : ", and ") << nonManifoldEdges
          << " edges shared by more than two triangles";
    }
    return s.str();
}

}  // namespace spindrift::geometry
