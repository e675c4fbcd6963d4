// spatial_face_order: every face once, ordered by where the face is, not by where it is
// listed, and close faces close together in the order.

#include "face_order.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <vector>

namespace glint {
namespace {

// A wavy sheet of n x n quads (two faces each), its faces listed in a random order.
Mesh shuffled_sheet(std::uint32_t n, std::uint32_t seed) {
    Mesh mesh;
    for (std::uint32_t y = 0; y <= n; ++y) {
        for (std::uint32_t x = 0; x <= n; ++x) {
            mesh.positions.push_back(
                {float(x), float(y), std::sin(0.3f * float(x)) * std::cos(0.2f * float(y))});
        }
    }
    const auto at = [&](std::uint32_t x, std::uint32_t y) { return y * (n + 1) + x; };
    for (std::uint32_t y = 0; y < n; ++y) {
        for (std::uint32_t x = 0; x < n; ++x) {
            mesh.faces.push_back({at(x, y), at(x + 1, y), at(x + 1, y + 1)});
            mesh.faces.push_back({at(x, y), at(x + 1, y + 1), at(x, y + 1)});
        }
    }
    std::shuffle(mesh.faces.begin(), mesh.faces.end(), std::mt19937(seed));
    return mesh;
}

Vec3 centroid(const Mesh& mesh, std::uint32_t f) {
    const auto& face = mesh.faces[f];
    return (mesh.positions[face[0]] + mesh.positions[face[1]] + mesh.positions[face[2]]) *
           (1.0f / 3.0f);
}

// The summed distance between the centroids of faces one after the other in `order`.
double path_length(const Mesh& mesh, const std::vector<std::uint32_t>& order) {
    double sum = 0;
    for (std::size_t i = 1; i < order.size(); ++i) {
        sum += length(centroid(mesh, order[i]) - centroid(mesh, order[i - 1]));
    }
    return sum;
}

TEST(SpatialFaceOrder, HoldsEveryFaceOnce) {
    const Mesh mesh = shuffled_sheet(40, 1);
    std::vector<std::uint32_t> order = spatial_face_order(mesh);
    ASSERT_EQ(order.size(), mesh.faces.size());
    std::sort(order.begin(), order.end());
    for (std::uint32_t f = 0; f < order.size(); ++f) ASSERT_EQ(order[f], f);
}

TEST(SpatialFaceOrder, FollowsWhereFacesAreNotTheirListing) {
    const Mesh a = shuffled_sheet(40, 1), b = shuffled_sheet(40, 2);
    const std::vector<std::uint32_t> in_a = spatial_face_order(a), in_b = spatial_face_order(b);
    ASSERT_EQ(in_a.size(), in_b.size());
    for (std::size_t i = 0; i < in_a.size(); ++i) {
        const Vec3 p = centroid(a, in_a[i]), q = centroid(b, in_b[i]);
        ASSERT_TRUE(p.x == q.x && p.y == q.y && p.z == q.z) << "position " << i;
    }
}

TEST(SpatialFaceOrder, KeepsCloseFacesTogether) {
    const Mesh mesh = shuffled_sheet(60, 3);
    std::vector<std::uint32_t> listed(mesh.faces.size());
    std::iota(listed.begin(), listed.end(), 0u);
    // A random listing walks about a third of the sheet a step; the order, about a face.
    EXPECT_LT(path_length(mesh, spatial_face_order(mesh)), 0.1 * path_length(mesh, listed));
}

TEST(SpatialFaceOrder, PutsFacesWithCornersNotFiniteLast) {
    Mesh mesh = shuffled_sheet(4, 4);
    mesh.positions.push_back({std::nanf(""), 0, 0});
    mesh.faces.insert(mesh.faces.begin(),
                      {static_cast<std::uint32_t>(mesh.positions.size() - 1), 0, 1});
    const std::vector<std::uint32_t> order = spatial_face_order(mesh);
    ASSERT_EQ(order.size(), mesh.faces.size());
    EXPECT_EQ(order.back(), 0u);
}

TEST(SpatialFaceOrder, KeepsTheListingWhereFacesCoincide) {
    Mesh mesh;
    mesh.positions = {{1, 2, 3}};
    mesh.faces.assign(5, {0, 0, 0});
    EXPECT_EQ(spatial_face_order(mesh), (std::vector<std::uint32_t>{0, 1, 2, 3, 4}));
    EXPECT_TRUE(spatial_face_order(Mesh{}).empty());
}

}  // namespace
}  // namespace glint
