#pragma once
// OsMesaContext: OffscreenContext on Mesa's off-screen interface (libOSMesa,
// Debian libosmesa6-dev). Mesa rasterizes in software (llvmpipe or softpipe)
// into a buffer owned by this object: RGBA, 8 bits per channel, 24-bit depth.

#include <vector>

#include "OffscreenContext.h"

struct osmesa_context;  // = OSMesaContext of <GL/osmesa.h>

namespace vrths {

class OsMesaContext final : public OffscreenContext {
public:
    /// Creates the context and its buffer; throws std::runtime_error.
    OsMesaContext(int width, int height);
    ~OsMesaContext() override;
    OsMesaContext(const OsMesaContext&) = delete;
    OsMesaContext& operator=(const OsMesaContext&) = delete;

    int width() const override { return m_width; }
    int height() const override { return m_height; }
    bool makeCurrent() override;
    Image readPixels() override;
    std::string renderer() const override;

private:
    int m_width;
    int m_height;
    std::vector<unsigned char> m_buffer;  // RGBA, bottom row first (OSMesa's default)
    osmesa_context* m_context = nullptr;
};

}  // namespace vrths
