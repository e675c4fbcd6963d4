// Every ISA's leaf kernel against the scalar Moeller-Trumbore test, bit for bit: random
// blocks of every size up to 40 (so every tail length of every width), with zero-area and
// duplicated triangles, NaN rays, and rays starting with an existing closest hit.

#include <gtest/gtest.h>

#include <random>

#include "glint/moller_trumbore.h"
#include "simd/leaf_block.h"
#include "test_support.h"

namespace glint {
namespace {

TEST(LeafKernel, EveryIsaMatchesTheScalarTest) {
    std::mt19937 rng(77);
    int isas_tested = 0;
    for (Isa isa : {Isa::scalar, Isa::sse4, Isa::avx2, Isa::avx512}) {
        if (!isa_supported(isa)) continue;
        ++isas_tested;
        const simd::LeafKernel kernel = simd::leaf_kernel(isa);
        for (std::size_t count = 1; count <= 40; ++count) {
            FlatScene flat = testing::make_soup(testing::SoupKind::zero_area, count, count);
            if (count > 2) flat.full[1] = flat.full[0];  // an exact duplicate: the tie rule
            simd::LeafBlock block;
            block.gather(flat, flat.triangles);
            auto rays = testing::mixed_rays(flat, 200, count + 5);
            rays[0].origin.x = std::nanf("");
            for (std::size_t r = 0; r < rays.size(); ++r) {
                Hit expected{kMissPrim, rays[r].tfar}, actual = expected;
                if (r % 5 == 1) {  // an earlier hit that some triangles beat and some do not
                    expected = actual = Hit{static_cast<std::uint32_t>(rng() % count), 1.5f, 0, 0};
                }
                for (std::uint32_t id = 0; id < count; ++id) {
                    intersect_moller_trumbore(rays[r].origin, rays[r].direction, rays[r].tnear,
                                              flat.full[id], id, expected);
                }
                kernel(block, rays[r].origin, rays[r].direction, rays[r].tnear, actual);
                ASSERT_TRUE(testing::hits_identical(std::span(&expected, 1), std::span(&actual, 1)))
                    << to_string(isa) << ", " << count << " triangles, ray " << r;
            }
        }
    }
    EXPECT_GE(isas_tested, 2);
}

TEST(LeafKernel, IsaNamesRoundTrip) {
    for (Isa isa : {Isa::automatic, Isa::scalar, Isa::sse4, Isa::avx2, Isa::avx512}) {
        EXPECT_EQ(parse_isa(to_string(isa)), isa);
    }
    EXPECT_FALSE(parse_isa("neon").has_value());
    EXPECT_NE(resolve_isa(Isa::automatic), Isa::automatic);
    EXPECT_TRUE(isa_supported(resolve_isa(Isa::automatic)));
}

}  // namespace
}  // namespace glint
