#pragma once
// What the GL tests share: one headless context for the whole test program, and image
// comparisons that leave a diff picture behind when they fail.

#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "glint/image.h"
#include "glint/render/egl_context.h"

namespace glint::testing {

/// The process's EGL context, created on first use (a GL test without one fails with
/// EGL's reason rather than skipping: these machines always have Mesa's llvmpipe).
render::EglContext& gl_context();

/// Checks that at least `min_fraction` of the pixels not excluded are within `tolerance`
/// per channel. On failure writes NAME-actual.png, NAME-expected.png and NAME-diff.png
/// into $GLINT_TEST_ARTIFACTS (default: the build's test-artifacts/ folder) and names them.
::testing::AssertionResult images_match(const std::string& name, const Image& actual,
                                        const Image& expected, int tolerance,
                                        double min_fraction,
                                        std::span<const std::uint8_t> excluded = {});

/// Compares `frame` with tests/golden/FILE (within 2/255 on 99.5% of the pixels), or, when
/// GLINT_REFRESH_GOLDEN=1 (scripts/refresh-golden), rewrites FILE and skips the test.
void expect_matches_golden(const Image& frame, const std::string& file);

}  // namespace glint::testing
