#include "face_order.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "glint/ray.h"

namespace glint {

namespace {

// x's low 21 bits, two zero bits after each.
std::uint64_t spread_bits(std::uint64_t x) {
    x &= 0x1FFFFF;
    x = (x | x << 32) & 0x1F00000000FFFFull;
    x = (x | x << 16) & 0x1F0000FF0000FFull;
    x = (x | x << 8) & 0x100F00F00F00F00Full;
    x = (x | x << 4) & 0x10C30C30C30C30C3ull;
    x = (x | x << 2) & 0x1249249249249249ull;
    return x;
}

}  // namespace

std::vector<std::uint32_t> spatial_face_order(const Mesh& mesh) {
    Vec3 lo{kInfinity, kInfinity, kInfinity}, hi{-kInfinity, -kInfinity, -kInfinity};
    for (const Vec3& p : mesh.positions) {
        if (!is_finite(p)) continue;
        lo = min(lo, p);
        hi = max(hi, p);
    }
    constexpr float kSteps = 2097151.0f;  // 2^21 - 1
    const auto step = [&](float c, int axis) -> std::uint64_t {
        const float extent = hi[axis] - lo[axis];
        const float u = extent > 0.0f ? (c - lo[axis]) / extent : 0.0f;
        return static_cast<std::uint64_t>(std::clamp(u, 0.0f, 1.0f) * kSteps);
    };
    std::vector<std::pair<std::uint64_t, std::uint32_t>> keyed(mesh.faces.size());
    for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
        const auto& face = mesh.faces[f];
        const Vec3 c =
            (mesh.positions[face[0]] + mesh.positions[face[1]] + mesh.positions[face[2]]) *
            (1.0f / 3.0f);
        std::uint64_t code = ~std::uint64_t{0};  // not finite: last
        if (is_finite(c)) {
            code = spread_bits(step(c.x, 0)) | spread_bits(step(c.y, 1)) << 1 |
                   spread_bits(step(c.z, 2)) << 2;
        }
        keyed[f] = {code, static_cast<std::uint32_t>(f)};
    }
    std::sort(keyed.begin(), keyed.end());
    std::vector<std::uint32_t> order(keyed.size());
    for (std::size_t r = 0; r < keyed.size(); ++r) order[r] = keyed[r].second;
    return order;
}

}  // namespace glint
