#pragma once
// A node's rays as structure of arrays, the form the recursion moves them in (after Afra
// 2012): one array per field, so that the SIMD filter reads W rays' origins with one load
// each and compacts the survivors with one compress-and-store per field. A node's stream is
// a prefix of its parent's, so filtering moves rays in place and a level reads its rays
// linearly.

#include <algorithm>
#include <bit>
#include <cstdint>
#include <span>
#include <vector>

#include "glint/ray.h"
#include "glint/vec.h"
#include "lanes.h"

namespace glint::simd {

/// The fields of a ray record: 32 bytes a ray. The id is stored as the bits of a float (the
/// kernels only move it), so that every field is moved by the same code. The inverse
/// directions the slab test needs are not stored: the filter computes them (three vector
/// divisions a block), which costs less than moving them through every level, since the top
/// levels' streams do not fit in cache. Nor is tnear: see RayStarts.
enum RayField { ox, oy, oz, dx, dy, dz, tfar, id, kRayFields };

/// Where the rays of a trace start, which their records leave out: every filter moves every
/// field of every ray it keeps, and a ninth field cost the top levels, which stream their
/// rays at the memory's bandwidth, an eighth more traffic (dragon-room:4's primary rays
/// traced 5-8% faster without it; docs/tracer.md). Most traces start every ray at one
/// tnear (camera and reflection rays do). The filters cull with `floor`, which is no larger
/// than any traceable ray's tnear, so they keep every ray that they would keep with its own
/// (and maybe more); the leaves test each ray's own tnear, read from the caller's rays by id
/// when not every traceable ray starts at `floor`.
struct RayStarts {
    float floor = 0;             // finite, so that the empty interval of store_ray stays empty
    const Ray* by_id = nullptr;  // null when every traceable ray's tnear equals floor

    /// The starts of `rays`, as load_rays finds them: the least and the greatest tnear of
    /// their traceable rays (+inf and -inf when there are none).
    static RayStarts of(std::span<const Ray> rays, float least, float greatest) {
        if (!(least <= greatest)) return {};  // no traceable ray: none can hit
        // + 0 turns -0 into +0: the two compare alike, and the floor is then the same bits
        // whichever of them the minimum picked.
        return {least + 0.0f, least == greatest ? nullptr : rays.data()};
    }
};

/// A view of `size` rays; the arrays belong to a RayStreamStorage.
struct RayStream {
    float* fields[kRayFields] = {};
    std::size_t size = 0;

    RayStream first(std::size_t n) const {
        RayStream prefix = *this;
        prefix.size = n;
        return prefix;
    }
    /// Records [begin, end).
    RayStream part(std::size_t begin, std::size_t end) const {
        RayStream range;
        for (int f = 0; f < kRayFields; ++f) range.fields[f] = fields[f] + begin;
        range.size = end - begin;
        return range;
    }
    Vec3 origin(std::size_t i) const { return {fields[ox][i], fields[oy][i], fields[oz][i]}; }
    Vec3 direction(std::size_t i) const { return {fields[dx][i], fields[dy][i], fields[dz][i]}; }
    std::uint32_t ray_id(std::size_t i) const { return std::bit_cast<std::uint32_t>(fields[id][i]); }
};

/// Writes `r` as record i of `s`, under the id given: what the filters and leaves read (its
/// tnear is the RayStarts'). An untraceable ray gets tfar = -inf, an interval that no filter
/// passes from a finite floor, so it never reaches a leaf below the root; and at a leaf no t
/// is less than -inf, so it hits nothing. This is the record's statement, one ray at a time;
/// the tracer loads its streams with the ISA's load_rays kernel (kernels.h), which writes the
/// same bits.
inline void store_ray(const RayStream& s, std::size_t i, const Ray& r, std::uint32_t ray_id) {
    const bool traceable = ray_is_traceable(r);
    const float values[kRayFields] = {r.origin.x,    r.origin.y,    r.origin.z,
                                      r.direction.x, r.direction.y, r.direction.z,
                                      traceable ? r.tfar : -kInfinity,
                                      std::bit_cast<float>(ray_id)};
    for (int f = 0; f < kRayFields; ++f) s.fields[f][i] = values[f];
}

/// Owns the arrays of a stream. Each array has kMaxLanes floats of slack past the capacity,
/// so a kernel may load a whole vector at a stream's last ray, and store whole vectors into
/// a stream that is its output (the lanes past the records it writes land in the slack).
class RayStreamStorage {
public:
    /// A stream of n rays (contents kept when n fits the capacity, lost otherwise). The
    /// capacity grows to powers of two, so that storages reused for streams of varying size
    /// (the tracer's pool) soon all fit and stop allocating.
    RayStream view(std::size_t n) {
        if (n > capacity_ || data_.empty()) {  // never null fields, even for no rays
            capacity_ = std::bit_ceil(std::max<std::size_t>(n, 64));
            data_.assign(kRayFields * stride(), 0.0f);
        }
        RayStream s;
        for (int f = 0; f < kRayFields; ++f) s.fields[f] = data_.data() + f * stride();
        s.size = n;
        return s;
    }

    std::size_t capacity() const { return capacity_; }

private:
    std::size_t stride() const { return capacity_ + kMaxLanes; }
    std::vector<float> data_;
    std::size_t capacity_ = 0;
};

}  // namespace glint::simd
