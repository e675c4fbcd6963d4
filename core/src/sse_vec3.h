#pragma once
// A Vec3 into and out of an SSE register (x, y, z in lanes 0-2) with loads and stores of
// exactly its 12 bytes. Built from the three floats instead, GCC 12 assembles the register
// through the stack, and the wide reload of narrow stores stalls store forwarding: in
// flattening's loop over every face of every frame, that cost more than the arithmetic.

#include <immintrin.h>

#include "glint/vec.h"

namespace glint::sse {

static_assert(sizeof(Vec3) == 12, "x, y, z follow each other");

// The 8-byte halves move with _mm_loadl_epi64 and _mm_storel_epi64, whose pointers are of
// unaligned types: a Vec3 is only 4-byte aligned, and _mm_load_sd reads a double.

/// x, y, z in lanes 0-2 and 0 in lane 3.
inline __m128 load(const Vec3& p) {
    const __m128 xy = _mm_castsi128_ps(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(&p)));
    return _mm_movelh_ps(xy, _mm_load_ss(&p.z));
}

/// Lanes 0-2 into p.
inline void store(Vec3& p, __m128 v) {
    _mm_storel_epi64(reinterpret_cast<__m128i*>(&p), _mm_castps_si128(v));
    _mm_store_ss(&p.z, _mm_movehl_ps(v, v));
}

}  // namespace glint::sse
