#pragma once
// 8-bit RGB images: what both renderers produce, PNG files (stb), and the tolerance
// comparison the golden-image and reference tests use.

#include <cstdint>
#include <filesystem>
#include <span>
#include <vector>

namespace glint {

/// Rows top to bottom, 3 bytes per pixel, sRGB encoded.
struct Image {
    int width = 0, height = 0;
    std::vector<std::uint8_t> rgb;

    std::size_t pixel_count() const {
        return static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
    }
};

/// Writes a PNG; throws std::runtime_error naming the path on failure. The file appears
/// complete or not at all (written beside it, then renamed).
void write_png(const std::filesystem::path& path, const Image& image);
/// Reads an 8-bit RGB(A) PNG (alpha dropped); throws std::runtime_error with stb's reason.
Image read_png(const std::filesystem::path& path);

struct ImageComparison {
    std::size_t compared = 0;  // pixels not excluded
    std::size_t within = 0;    // of those, every channel within the tolerance
    int max_difference = 0;    // largest channel difference over compared pixels
    double fraction_within() const {
        return compared == 0 ? 1.0 : static_cast<double>(within) / static_cast<double>(compared);
    }
};

/// Compares images of equal size (std::invalid_argument otherwise). `excluded`, if not
/// empty, has one byte per pixel; non-zero pixels are not compared.
ImageComparison compare_images(const Image& a, const Image& b, int tolerance,
                               std::span<const std::uint8_t> excluded = {});

/// |a - b| per channel, scaled by `gain` and clamped, for looking at a failed comparison.
Image difference_image(const Image& a, const Image& b, int gain = 8);

}  // namespace glint
