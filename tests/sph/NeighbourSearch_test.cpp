#include "sph/NeighbourSearch.h"

#include "core/Dictionary.h"
#include "core/Error.h"
#include "core/Parallel.h"
#include "sph/ParticleSet.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace spindrift::sph {
namespace {

using Lists = std::vector<std::vector<Index>>;

// Brute force: every j (!= i when the sets are the same) with the search's own distance
// arithmetic, sorted.
Lists bruteForce(const VectorField& q, const VectorField& t, Real H, bool same) {
    Lists out(q.size());
    for (std::size_t i = 0; i < q.size(); ++i) {
        for (std::size_t j = 0; j < t.size(); ++j) {
            if (same && i == j) {
                continue;
            }
            const Real r2 =
                distanceSquared(q.x()[i] - t.x()[j], q.y()[i] - t.y()[j], q.z()[i] - t.z()[j]);
            if (r2 < H * H) {
                out[i].push_back(static_cast<Index>(j));
            }
        }
    }
    return out;
}

Lists sorted(const NeighbourList& l) {
    Lists out(l.size());
    for (Index i = 0; i < l.size(); ++i) {
        out[i].assign(l[i].begin(), l[i].end());
        std::sort(out[i].begin(), out[i].end());
    }
    return out;
}

VectorField randomBox(std::size_t n, const Vec3d& lo, const Vec3d& hi, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(0, 1);
    VectorField v;
    for (std::size_t i = 0; i < n; ++i) {
        v.push_back(Vec3d(lo.x() + (hi.x() - lo.x()) * u(rng), lo.y() + (hi.y() - lo.y()) * u(rng),
                          lo.z() + (hi.z() - lo.z()) * u(rng))
                        .cast<Real>());
    }
    return v;
}

// Dense Gaussian clusters of very different widths plus isolated far points: cells with
// many points next to empty space, and a sparse spread for the hash tables.
VectorField clustered(unsigned seed) {
    std::mt19937 rng(seed);
    std::normal_distribution<double> g(0, 1);
    VectorField v;
    const Vec3d centres[] = {{-0.7, 0.2, -0.1}, {0.35, -0.4, 0.6}, {0.0, 0.0, 0.0}};
    const double widths[] = {0.02, 0.08, 0.25};
    const int counts[] = {400, 800, 800};
    for (int c = 0; c < 3; ++c) {
        for (int i = 0; i < counts[c]; ++i) {
            v.push_back((centres[c] + widths[c] * Vec3d(g(rng), g(rng), g(rng))).cast<Real>());
        }
    }
    for (int i = 0; i < 40; ++i) {
        v.push_back((Vec3d(g(rng), g(rng), g(rng)) * 0.8).cast<Real>());
    }
    return v;
}

// A cubic lattice whose spacing is a power-of-two fraction of H: every coordinate is exact
// in float, points lie on cell faces (of the unwidened grid) and pairs at exactly H apart
// (excluded: the test is strict) abound, starting at negative coordinates.
VectorField exactLattice(Real H) {
    VectorField v;
    const Real d = H / 2;
    for (int i = -7; i < 7; ++i) {
        for (int j = -7; j < 7; ++j) {
            for (int k = -7; k < 7; ++k) {
                v.push_back(Vec3(i * d, j * d, k * d));
            }
        }
    }
    return v;
}

// A lattice of spacing H/2 = 0.05 with no exact representation, offset to negative
// coordinates, as sphSample writes: distances land within rounding of H.
VectorField roundedLattice() {
    VectorField v;
    for (int i = 0; i < 12; ++i) {
        for (int j = 0; j < 12; ++j) {
            for (int k = 0; k < 12; ++k) {
                v.push_back(Vec3(Real(-0.37) + Real(0.05) * i, Real(-0.61) + Real(0.05) * j,
                                 Real(0.005) + Real(0.05) * k));
            }
        }
    }
    return v;
}

// Points on either side of, and at, the widened cell faces the grid uses, with partners
// at distances just below, at and above H across those faces.
VectorField cellFacePoints(Real H) {
    VectorField v;
    const double cell = double(H) * (1.0 + std::ldexp(1.0, -20));
    for (int c = -3; c <= 3; ++c) {
        const Real face = static_cast<Real>(c * cell);
        for (Real x : {std::nextafter(face, -1e9f), face, std::nextafter(face, 1e9f)}) {
            for (Real dx : {std::nextafter(H, 0.0f), H, std::nextafter(H, 2 * H), Real(0.5) * H}) {
                v.push_back(Vec3(x, Real(0.1) * c, 0));
                v.push_back(Vec3(x + dx, Real(0.1) * c, 0));
                v.push_back(Vec3(x, Real(0.1) * c + dx, Real(-1e-3)));
            }
        }
    }
    return v;
}

const NeighbourScheme schemes[] = {NeighbourScheme::indexSort, NeighbourScheme::zIndexSort,
                                   NeighbourScheme::spatialHashing,
                                   NeighbourScheme::compactHashing};

void expectExact(const VectorField& fluid,
                 const VectorField* boundary,
                 Real H,
                 const std::string& what) {
    const Lists ff = bruteForce(fluid, fluid, H, true);
    const Lists fb = boundary ? bruteForce(fluid, *boundary, H, false) : Lists{};
    std::int64_t pairs = 0;
    for (const auto& l : ff) {
        pairs += static_cast<std::int64_t>(l.size());
    }
    ASSERT_GT(pairs, 0) << what << ": a test set without neighbours checks nothing";
    for (NeighbourScheme s : schemes) {
        NeighbourSearchSettings settings;
        settings.scheme = s;
        NeighbourSearch search(H, settings);
        if (boundary) {
            search.setBoundary(*boundary);
        }
        search.update(fluid);
        EXPECT_EQ(sorted(search.fluidNeighbours()), ff) << what << ", " << toString(s);
        if (boundary) {
            EXPECT_EQ(sorted(search.boundaryNeighbours()), fb) << what << ", " << toString(s);
        }
        for (Index i = 0; i < static_cast<Index>(fluid.size()); ++i) {
            std::vector<Index> fly;
            search.forEachNeighbour(i, [&](Index j) { fly.push_back(j); });
            std::sort(fly.begin(), fly.end());
            ASSERT_EQ(fly, ff[i]) << what << ", " << toString(s) << ", on the fly, i = " << i;
            if (boundary) {
                std::vector<Index> b;
                search.forEachBoundaryNeighbour(i, [&](Index j, const Vec3& xij, Real r2) {
                    EXPECT_EQ(xij, fluid[i] - (*boundary)[j]);
                    EXPECT_EQ(r2, distanceSquared(xij.x(), xij.y(), xij.z()));
                    b.push_back(j);
                });
                std::sort(b.begin(), b.end());
                ASSERT_EQ(b, fb[i]) << what << ", " << toString(s) << ", boundary on the fly";
            }
        }
    }
}

TEST(NeighbourSearch, RandomSetMatchesBruteForce) {
    expectExact(randomBox(2500, {-0.6, -0.5, -0.55}, {0.4, 0.5, 0.45}, 1), nullptr, Real(0.1),
                "random");
}

TEST(NeighbourSearch, ClusteredSetMatchesBruteForce) {
    const VectorField boundary = randomBox(1000, {-1, -1, -1}, {1, 1, 1}, 9);
    expectExact(clustered(2), &boundary, Real(0.05), "clustered");
}

TEST(NeighbourSearch, LatticesOnCellFacesMatchBruteForce) {
    expectExact(exactLattice(Real(0.5)), nullptr, Real(0.5), "exact lattice");
    const VectorField fluid = roundedLattice();
    VectorField wall;  // a plane of boundary particles under the lattice, same spacing
    for (int i = -2; i < 14; ++i) {
        for (int k = -2; k < 14; ++k) {
            wall.push_back(
                Vec3(Real(-0.37) + Real(0.05) * i, Real(-0.66), Real(0.005) + Real(0.05) * k));
        }
    }
    expectExact(fluid, &wall, Real(0.1), "rounded lattice");
    const VectorField faces = cellFacePoints(Real(0.1));
    expectExact(faces, &faces, Real(0.1), "cell faces");
}

TEST(NeighbourSearch, SparseSetWithHashCollisions) {
    // 300 points over a box 80 cells wide: m = 2n buckets for far more cells than points,
    // so most of the 27 cells looked up share buckets with unrelated cells.
    VectorField pts = randomBox(300, {-2, -2, -2}, {2, 2, 2}, 4);
    for (int i = 0; i < 100; ++i) {  // pairs so that there are neighbours to find
        pts.push_back(pts[i] + Vec3(Real(0.02), Real(-0.01), Real(0.015)));
    }
    expectExact(pts, &pts, Real(0.05), "sparse");
}

TEST(NeighbourSearch, PointQueriesMatchBruteForce) {
    const VectorField fluid = clustered(5);
    const VectorField probes = randomBox(500, {-1.5, -1.5, -1.5}, {1.5, 1.5, 1.5}, 6);
    const Real H = 0.07f;
    const Lists expected = bruteForce(probes, fluid, H, false);
    for (NeighbourScheme s : schemes) {
        NeighbourSearchSettings settings;
        settings.scheme = s;
        NeighbourSearch search(H, settings);
        search.setBoundary(fluid);
        search.update(fluid);
        for (std::size_t p = 0; p < probes.size(); ++p) {
            std::vector<Index> got, gotBoundary;
            search.forEachNeighbourOf(probes[p], [&](Index j) { got.push_back(j); });
            search.forEachBoundaryNeighbourOf(probes[p],
                                              [&](Index j) { gotBoundary.push_back(j); });
            std::sort(got.begin(), got.end());
            std::sort(gotBoundary.begin(), gotBoundary.end());
            ASSERT_EQ(got, expected[p]) << toString(s) << ", probe " << p;
            ASSERT_EQ(gotBoundary, expected[p]) << toString(s) << ", probe " << p;
        }
    }
}

TEST(NeighbourSearch, ReorderingKeepsTheSetConsistent) {
    for (NeighbourScheme s : schemes) {
        NeighbourSearchSettings settings;
        settings.scheme = s;
        settings.sortInterval = 2;
        NeighbourSearch search(Real(0.08), settings);
        ParticleSet fluid;
        fluid.positions() = randomBox(2000, {-0.5, -0.5, -0.5}, {0.5, 0.5, 0.5}, 11);
        auto& id = fluid.addLabel("id");
        for (Index i = 0; i < 2000; ++i) {
            id[i] = i;
        }
        const VectorField original = fluid.positions();
        for (int step = 0; step < 3; ++step) {
            const std::vector<Index> before = fluid.label("id");
            const bool reordered = search.update(fluid);
            EXPECT_EQ(reordered, step % 2 == 0) << toString(s);
            // positions travel with their ids
            for (Index i = 0; i < 2000; ++i) {
                ASSERT_EQ(fluid.positions()[i], original[fluid.label("id")[i]]);
            }
            if (reordered) {
                for (Index i = 0; i < 2000; ++i) {
                    ASSERT_EQ(fluid.label("id")[i], before[search.permutation()[i]]);
                }
            }
            EXPECT_EQ(sorted(search.fluidNeighbours()),
                      bruteForce(fluid.positions(), fluid.positions(), Real(0.08), true))
                << toString(s) << " step " << step;
        }
    }
}

TEST(NeighbourSearch, ReordersAtTheGivenSteps) {
    NeighbourSearchSettings settings;
    settings.sortInterval = 5;
    NeighbourSearch search(Real(0.1), settings);
    ParticleSet fluid;
    fluid.positions() = randomBox(500, {0, 0, 0}, {1, 1, 1}, 3);
    // a run restarted at step 7 sorts at 10 and 15, as the uninterrupted run did
    for (std::int64_t step = 7; step < 17; ++step) {
        EXPECT_EQ(search.update(fluid, step), step % 5 == 0) << step;
    }
    NeighbourSearch counting(Real(0.1), settings);
    EXPECT_TRUE(counting.update(fluid));  // without steps: the first call, then every 5th
    for (int k = 1; k < 5; ++k) {
        EXPECT_FALSE(counting.update(fluid));
    }
    EXPECT_TRUE(counting.update(fluid));
}

TEST(NeighbourSearch, ListsDoNotDependOnTheThreadCount) {
    // large enough for every parallel loop of the search to run in parallel
    const VectorField fluid = randomBox(12000, {-1, -1, -1}, {1, 1, 1}, 8);
    const VectorField wall = randomBox(6000, {-1.1, -1.1, -1.1}, {1.1, 1.1, 1.1}, 10);
    const int threads = threadCount();
    for (NeighbourScheme s : schemes) {
        NeighbourSearchSettings settings;
        settings.scheme = s;
        NeighbourSearch one(Real(0.08), settings), two(Real(0.08), settings);
        one.setBoundary(wall);
        two.setBoundary(wall);
        setThreadCount(1);
        one.update(fluid);
        setThreadCount(2);
        two.update(fluid);
        EXPECT_EQ(one.fluidNeighbours().indices(), two.fluidNeighbours().indices()) << toString(s);
        EXPECT_EQ(one.fluidNeighbours().offsets(), two.fluidNeighbours().offsets()) << toString(s);
        EXPECT_EQ(one.boundaryNeighbours().indices(), two.boundaryNeighbours().indices());
        EXPECT_GT(one.fluidNeighbours().pairCount(), 12000);
    }
    setThreadCount(threads);
}

TEST(NeighbourSearch, RefreshedBoundaryListsAreTheFullUpdates) {
    // Walls moved under a fluid that stayed: the boundary-only refresh gives the lists of
    // a full update, to the index, and leaves the fluid lists as they were.
    const VectorField fluid = randomBox(12000, {-1, -1, -1}, {1, 1, 1}, 8);
    const VectorField before = randomBox(6000, {-1.1, -1.1, -1.1}, {1.1, 1.1, 1.1}, 10);
    VectorField after = before;
    for (std::size_t b = 0; b < after.size(); ++b) {
        after.set(b, after[b] + Vec3(Real(0.013), Real(-0.021), Real(0.004)));
    }
    for (NeighbourScheme s : schemes) {
        NeighbourSearchSettings settings;
        settings.scheme = s;
        NeighbourSearch moved(Real(0.08), settings), fresh(Real(0.08), settings);
        moved.setBoundary(before);
        moved.update(fluid);
        const auto fluidLists = moved.fluidNeighbours().indices();
        const auto updates = moved.updates();
        moved.setBoundary(after);
        moved.refreshBoundary();
        fresh.setBoundary(after);
        fresh.update(fluid);
        EXPECT_EQ(moved.boundaryNeighbours().offsets(), fresh.boundaryNeighbours().offsets())
            << toString(s);
        EXPECT_EQ(moved.boundaryNeighbours().indices(), fresh.boundaryNeighbours().indices())
            << toString(s);
        EXPECT_EQ(moved.fluidNeighbours().indices(), fluidLists) << toString(s);
        EXPECT_EQ(moved.updates(), updates);  // not an update: the sort schedule stands
        EXPECT_GT(moved.boundaryNeighbours().pairCount(), 1000) << toString(s);
    }
}

TEST(NeighbourSearch, EmptyAndSingleSets) {
    for (NeighbourScheme s : schemes) {
        NeighbourSearchSettings settings;
        settings.scheme = s;
        NeighbourSearch search(Real(0.1), settings);
        search.update(VectorField());
        EXPECT_EQ(search.fluidNeighbours().size(), 0);
        int calls = 0;
        search.forEachNeighbourOf(Vec3::Zero(), [&](Index) { ++calls; });
        VectorField one;
        one.push_back(Vec3(-3, 2, 1));
        search.setBoundary(one);
        search.update(one);
        ASSERT_EQ(search.fluidNeighbours().size(), 1);
        EXPECT_EQ(search.fluidNeighbours().count(0), 0);
        ASSERT_EQ(search.boundaryNeighbours().count(0), 1);
        EXPECT_EQ(search.boundaryNeighbours()[0][0], 0);
        EXPECT_EQ(calls, 0);
    }
}

TEST(NeighbourSearch, BadInputIsAnError) {
    VectorField v = randomBox(10, {0, 0, 0}, {1, 1, 1}, 1);
    v.set(7, Vec3(0, std::numeric_limits<Real>::quiet_NaN(), 0));
    NeighbourSearch search(Real(0.1));
    try {
        search.update(v);
        FAIL() << "NaN accepted";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("point 7 at"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("NaN"), std::string::npos) << e.what();
    }
    EXPECT_THROW(NeighbourSearch(Real(0)), Error);
    try {
        NeighbourSearchSettings::read(
            Dictionary::parse("neighbourSearch\n{\n    type compactHash;\n}\n", "sphSchemes")
                .subDict("neighbourSearch"));
        FAIL() << "unknown scheme accepted";
    } catch (const Error& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("sphSchemes:3: neighbourSearch/type: unknown 'compactHash'; valid: "
                         "compactHashing, indexSort, spatialHashing, zIndexSort"),
                  std::string::npos)
            << m;
        EXPECT_NE(m.find("did you mean 'compactHashing'"), std::string::npos) << m;
    }
    const auto settings = NeighbourSearchSettings::read(
        Dictionary::parse("type zIndexSort; sortInterval 0; storeLists no;"));
    EXPECT_EQ(settings.scheme, NeighbourScheme::zIndexSort);
    EXPECT_EQ(settings.effectiveSortInterval(), 0);
    EXPECT_FALSE(settings.storeLists);
    EXPECT_EQ(NeighbourSearchSettings{}.effectiveSortInterval(), 100);
}

}  // namespace
}  // namespace spindrift::sph
