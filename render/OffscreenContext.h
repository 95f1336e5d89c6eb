#pragma once
// OffscreenContext: an OpenGL context that draws into memory, with no display
// and no GPU, so frames render headless (CI, servers). The scene drawer only
// needs a current context with legacy (compatibility-profile) GL and
// readPixels(); OsMesaContext is the implementation used today. Mesa 25.1
// dropped libOSMesa, so an EGL (surfaceless / pbuffer) backend can replace
// it behind this interface without touching the drawer.

#include <memory>
#include <string>

#include "Image.h"

namespace vrths {

class OffscreenContext {
public:
    virtual ~OffscreenContext() = default;
    virtual int width() const = 0;   ///< colour buffer width [px]
    virtual int height() const = 0;  ///< colour buffer height [px]
    /// Makes this context current on the calling thread; false on failure.
    /// Idempotent.
    virtual bool makeCurrent() = 0;
    /// Finishes pending GL work and returns the colour buffer (top row first).
    virtual Image readPixels() = 0;
    /// GL_RENDERER of the context (e.g. "llvmpipe (LLVM 15.0.6, 256 bits)").
    virtual std::string renderer() const = 0;
};

/// The default headless backend (OSMesa) at width x height [px], current on
/// return. Throws std::runtime_error when no context can be made.
std::unique_ptr<OffscreenContext> createOffscreenContext(int width, int height);

}  // namespace vrths
