#include "gl_test_support.h"

#include <cstdlib>
#include <filesystem>
#include <sstream>

namespace glint::testing {

render::EglContext& gl_context() {
    static const std::unique_ptr<render::EglContext> context = std::make_unique<render::EglContext>();
    context->make_current();
    return *context;
}

::testing::AssertionResult images_match(const std::string& name, const Image& actual,
                                        const Image& expected, int tolerance,
                                        double min_fraction,
                                        std::span<const std::uint8_t> excluded) {
    if (actual.width != expected.width || actual.height != expected.height) {
        return ::testing::AssertionFailure()
               << name << ": " << actual.width << "x" << actual.height << " against "
               << expected.width << "x" << expected.height;
    }
    const ImageComparison c = compare_images(actual, expected, tolerance, excluded);
    std::ostringstream summary;
    summary << name << ": " << c.within << " of " << c.compared << " pixels ("
            << 100.0 * c.fraction_within() << "%) within " << tolerance
            << "/255, largest difference " << c.max_difference << ", need "
            << 100.0 * min_fraction << "%";
    if (c.fraction_within() >= min_fraction) return ::testing::AssertionSuccess() << summary.str();

    const char* env = std::getenv("GLINT_TEST_ARTIFACTS");
    const std::filesystem::path dir = env && *env ? env : GLINT_TEST_ARTIFACTS_DIR;
    std::filesystem::create_directories(dir);
    write_png(dir / (name + "-actual.png"), actual);
    write_png(dir / (name + "-expected.png"), expected);
    write_png(dir / (name + "-diff.png"), difference_image(actual, expected));
    return ::testing::AssertionFailure() << summary.str() << "; images in " << dir.string();
}

void expect_matches_golden(const Image& frame, const std::string& file) {
    const std::filesystem::path golden = std::filesystem::path(GLINT_GOLDEN_DIR) / file;
    if (const char* refresh = std::getenv("GLINT_REFRESH_GOLDEN"); refresh && *refresh == '1') {
        write_png(golden, frame);
        GTEST_SKIP() << "rewrote " << golden;
    }
    EXPECT_TRUE(images_match("golden-" + golden.stem().string(), frame, read_png(golden), 2, 0.995));
}

}  // namespace glint::testing
