#pragma once
// Image: an 8-bit RGB raster (3 bytes per pixel, row-major, top row first),
// and PNG files through libpng's simplified API. Frames of the renderer and
// the images the tests compare are Images.

#include <cstdint>
#include <string>
#include <vector>

namespace vrths {

struct Image {
    int width = 0;                  ///< [px]
    int height = 0;                 ///< [px]
    std::vector<std::uint8_t> rgb;  ///< width * height * 3 bytes, top row first

    Image() = default;
    Image(int w, int h) : width(w), height(h), rgb(size_t(w) * size_t(h) * 3, 0) {}
    const std::uint8_t* pixel(int x, int y) const {
        return &rgb[(size_t(y) * size_t(width) + size_t(x)) * 3];
    }
    std::uint8_t* pixel(int x, int y) { return &rgb[(size_t(y) * size_t(width) + size_t(x)) * 3]; }
    bool empty() const { return width <= 0 || height <= 0; }
};

/// Writes an 8-bit RGB PNG (fast zlib setting); throws std::runtime_error.
void writePng(const std::string& path, const Image& image);
/// Reads any PNG as 8-bit RGB (alpha composed on black, grey and palettes
/// expanded, 16-bit reduced); throws std::runtime_error.
Image readPng(const std::string& path);

/// Box-filter reduction by an integer factor (supersampling anti-aliasing).
Image downsample(const Image& image, int factor);

}  // namespace vrths
