#pragma once
// The per-frame triangle arrays of the thesis (Figure 3): a compact one that the recursion
// partitions, and one that the leaves read by id. The thesis's full array also held the
// shading attributes; Glint builds those per hit instead (FullTriangle, FlatScene::full).

#include <array>
#include <cstddef>
#include <cstdint>

#include "glint/aabb.h"
#include "glint/vec.h"

namespace glint {

/// What the divide-and-conquer recursion moves around: 16 bytes. Its box counts in whole
/// steps of the frame's TriangleGrid (triangle_grid.h), rounded outwards, so that a split
/// moves 16 bytes a triangle where a box of floats would take 28: the splits of the large
/// nodes stream every triangle through memory, and are a third of a full-dragon frame.
struct Triangle {
    std::array<std::uint16_t, 3> lo, hi;  // grid steps
    std::uint32_t id = 0;

    float lo_at(int axis) const { return lo[static_cast<std::size_t>(axis)]; }
    float hi_at(int axis) const { return hi[static_cast<std::size_t>(axis)]; }
    /// Twice the box centre along an axis, in grid steps (exact in a float): the split key.
    float centroid2(int axis) const { return lo_at(axis) + hi_at(axis); }
    /// Its box in grid steps.
    Aabb grid_box() const {
        return {{lo_at(0), lo_at(1), lo_at(2)}, {hi_at(0), hi_at(1), hi_at(2)}};
    }
};
static_assert(sizeof(Triangle) == 16, "Triangle: six 16-bit bounds + 4-byte id");

/// What the intersection test reads of one triangle: 36 bytes, by triangle id. Flattening
/// writes only this and Triangle per frame; shading attributes stay in the scene until a hit
/// asks for them (FlatScene::full). The normal is not stored: the test computes it, with the
/// same bits, where it needs it (the leaves once per triangle, not per pair).
struct IntersectTriangle {
    Vec3 v0;      // world-space vertex
    Vec3 e1, e2;  // v1 - v0, v2 - v0

    /// e1 x e2, the unnormalised geometric normal; zero for zero-area triangles.
    Vec3 normal() const { return cross(e1, e2); }
};
static_assert(sizeof(IntersectTriangle) == 36, "IntersectTriangle: three packed Vec3");

/// Everything needed to intersect and shade one triangle.
struct FullTriangle {
    Vec3 v0, v1, v2;     // world-space vertices
    Vec3 e1, e2;         // v1 - v0, v2 - v0 (the intersection test uses these, not v1, v2)
    Vec3 ng;             // e1 x e2, unnormalised geometric normal; zero for zero-area triangles
    Vec3 n0, n1, n2;     // world-space vertex normals (unit length)
    Vec2 uv0, uv1, uv2;  // texture coordinates
    std::uint32_t material = 0;
};

}  // namespace glint
