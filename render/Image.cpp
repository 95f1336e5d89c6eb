#include "Image.h"

#include <png.h>

#include <algorithm>
#include <cstring>
#include <stdexcept>

namespace vrths {

void writePng(const std::string& path, const Image& image) {
    if (image.empty() || image.rgb.size() != size_t(image.width) * size_t(image.height) * 3)
        throw std::runtime_error("writePng: malformed image for " + path);
    png_image png;
    std::memset(&png, 0, sizeof png);
    png.version = PNG_IMAGE_VERSION;
    png.width = png_uint_32(image.width);
    png.height = png_uint_32(image.height);
    png.format = PNG_FORMAT_RGB;
    png.flags = PNG_IMAGE_FLAG_FAST;  // frames: speed over a few percent of size
    if (!png_image_write_to_file(&png, path.c_str(), 0, image.rgb.data(), png_int_32(image.width * 3),
                                 nullptr)) {
        const std::string msg = png.message;
        png_image_free(&png);
        throw std::runtime_error("cannot write " + path + ": " + msg);
    }
}

Image readPng(const std::string& path) {
    png_image png;
    std::memset(&png, 0, sizeof png);
    png.version = PNG_IMAGE_VERSION;
    if (!png_image_begin_read_from_file(&png, path.c_str()))
        throw std::runtime_error("cannot read " + path + ": " + png.message);
    png.format = PNG_FORMAT_RGB;
    Image image(int(png.width), int(png.height));
    if (!png_image_finish_read(&png, nullptr, image.rgb.data(), png_int_32(image.width * 3), nullptr)) {
        const std::string msg = png.message;
        png_image_free(&png);
        throw std::runtime_error("cannot decode " + path + ": " + msg);
    }
    return image;
}

Image downsample(const Image& image, int factor) {
    if (factor <= 1) return image;
    Image out(image.width / factor, image.height / factor);
    const int n = factor * factor;
    const size_t srcStride = size_t(image.width) * 3;
    std::vector<int> sum(size_t(out.width) * 3);
    for (int y = 0; y < out.height; ++y) {
        std::fill(sum.begin(), sum.end(), 0);
        for (int dy = 0; dy < factor; ++dy) {
            const std::uint8_t* src = &image.rgb[size_t(y * factor + dy) * srcStride];
            for (int x = 0; x < out.width; ++x)
                for (int dx = 0; dx < factor; ++dx, src += 3) {
                    sum[size_t(3 * x)] += src[0];
                    sum[size_t(3 * x + 1)] += src[1];
                    sum[size_t(3 * x + 2)] += src[2];
                }
        }
        std::uint8_t* dst = out.pixel(0, y);
        for (size_t i = 0; i < sum.size(); ++i) dst[i] = std::uint8_t((sum[i] + n / 2) / n);
    }
    return out;
}

}  // namespace vrths
