#include "OsMesaContext.h"

#include <GL/osmesa.h>

#include <stdexcept>

namespace vrths {

OsMesaContext::OsMesaContext(int width, int height) : m_width(width), m_height(height) {
    if (width <= 0 || height <= 0) throw std::runtime_error("OsMesaContext: the size must be positive");
    m_context = OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, nullptr);
    if (!m_context) throw std::runtime_error("OSMesa: cannot create a context");
    m_buffer.assign(size_t(width) * size_t(height) * 4, 0);
    if (!makeCurrent()) {
        OSMesaDestroyContext(m_context);
        throw std::runtime_error("OSMesa: cannot make the context current");
    }
}

OsMesaContext::~OsMesaContext() {
    if (m_context) OSMesaDestroyContext(m_context);
}

bool OsMesaContext::makeCurrent() {
    return OSMesaMakeCurrent(m_context, m_buffer.data(), GL_UNSIGNED_BYTE, m_width, m_height) == GL_TRUE;
}

Image OsMesaContext::readPixels() {
    glFinish();
    Image image(m_width, m_height);
    for (int y = 0; y < m_height; ++y) {
        const unsigned char* src = &m_buffer[size_t(m_height - 1 - y) * size_t(m_width) * 4];
        std::uint8_t* dst = image.pixel(0, y);
        for (int x = 0; x < m_width; ++x) {
            dst[3 * x] = src[4 * x];
            dst[3 * x + 1] = src[4 * x + 1];
            dst[3 * x + 2] = src[4 * x + 2];
        }
    }
    return image;
}

std::string OsMesaContext::renderer() const {
    const GLubyte* r = glGetString(GL_RENDERER);
    return r ? reinterpret_cast<const char*>(r) : "unknown";
}

std::unique_ptr<OffscreenContext> createOffscreenContext(int width, int height) {
    return std::make_unique<OsMesaContext>(width, height);
}

}  // namespace vrths
