#include "glint/image.h"

#include <algorithm>
#include <cstdlib>
#include <memory>
#include <stdexcept>
#include <string>
#include <system_error>

#include <stb_image.h>
#include <stb_image_write.h>

namespace glint {

void write_png(const std::filesystem::path& path, const Image& image) {
    if (image.width <= 0 || image.height <= 0 || image.rgb.size() != image.pixel_count() * 3) {
        throw std::invalid_argument("write_png: the image has no pixels or the wrong size");
    }
    std::filesystem::path partial = path;
    partial += ".partial";
    if (!stbi_write_png(partial.c_str(), image.width, image.height, 3, image.rgb.data(),
                        image.width * 3)) {
        std::error_code ignored;
        std::filesystem::remove(partial, ignored);
        throw std::runtime_error("cannot write PNG '" + path.string() + "'");
    }
    std::error_code ec;
    std::filesystem::rename(partial, path, ec);
    if (ec) {
        std::filesystem::remove(partial, ec);
        throw std::runtime_error("cannot write PNG '" + path.string() + "': " + ec.message());
    }
}

Image read_png(const std::filesystem::path& path) {
    int width = 0, height = 0, channels = 0;
    const std::unique_ptr<stbi_uc, decltype(&stbi_image_free)> pixels(
        stbi_load(path.c_str(), &width, &height, &channels, 3), &stbi_image_free);
    if (!pixels) {
        throw std::runtime_error("cannot read PNG '" + path.string() + "': " +
                                 stbi_failure_reason());
    }
    Image image;
    image.width = width;
    image.height = height;
    image.rgb.assign(pixels.get(), pixels.get() + image.pixel_count() * 3);
    return image;
}

ImageComparison compare_images(const Image& a, const Image& b, int tolerance,
                               std::span<const std::uint8_t> excluded) {
    if (a.width != b.width || a.height != b.height || a.rgb.size() != b.rgb.size()) {
        throw std::invalid_argument("compare_images: " + std::to_string(a.width) + "x" +
                                    std::to_string(a.height) + " against " +
                                    std::to_string(b.width) + "x" + std::to_string(b.height));
    }
    if (!excluded.empty() && excluded.size() != a.pixel_count()) {
        throw std::invalid_argument("compare_images: the exclusion mask has the wrong size");
    }
    ImageComparison result;
    for (std::size_t p = 0; p < a.pixel_count(); ++p) {
        if (!excluded.empty() && excluded[p]) continue;
        int worst = 0;
        for (std::size_t c = 0; c < 3; ++c) {
            worst = std::max(worst, std::abs(int{a.rgb[3 * p + c]} - int{b.rgb[3 * p + c]}));
        }
        ++result.compared;
        if (worst <= tolerance) ++result.within;
        result.max_difference = std::max(result.max_difference, worst);
    }
    return result;
}

Image difference_image(const Image& a, const Image& b, int gain) {
    Image diff;
    diff.width = a.width;
    diff.height = a.height;
    diff.rgb.resize(std::min(a.rgb.size(), b.rgb.size()));
    for (std::size_t i = 0; i < diff.rgb.size(); ++i) {
        diff.rgb[i] = static_cast<std::uint8_t>(
            std::min(255, std::abs(int{a.rgb[i]} - int{b.rgb[i]}) * gain));
    }
    return diff;
}

}  // namespace glint
