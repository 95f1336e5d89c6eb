#include "Animation.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <future>
#include <regex>
#include <stdexcept>

#include "models/Numbers.h"
#include "models/Parameters.h"

namespace vrths {

std::vector<double> frameTimes(double start, double end, double fps) {
    if (!(fps > 0)) throw std::invalid_argument("frameTimes: fps must be > 0");
    const long last = end > start ? long(std::floor((end - start) * fps + 1e-9)) : 0;
    std::vector<double> t;
    t.reserve(size_t(last + 1));
    for (long k = 0; k <= last; ++k) t.push_back(start + double(k) / fps);
    return t;
}

double autoExaggeration(double displacement) {
    if (!(displacement > 0)) return 1;
    const double x = 0.25 / displacement;
    const double p = std::pow(10.0, std::floor(std::log10(x)));
    const double m = x / p;
    return (m >= 5 ? 5 : m >= 2 ? 2 : 1) * p;
}

double autoPitchExaggeration(double pitch) { return pitch > 0 ? autoExaggeration(pitch / 0.24) : 0.0; }

SceneStyle sceneStyleFor(const RunRecording& run, double exaggeration) {
    SceneStyle st;
    st.command = run.command();
    st.controller = run.controller();
    st.specimen = run.specimen();
    st.numberedTables = run.numberedTables();
    const double maxTable = run.maxTableDisplacement();
    st.exaggeration = exaggeration > 0
                          ? exaggeration
                          : autoExaggeration(std::max(maxTable, 0.5 * run.maxMassDisplacement()));
    st.traceRange = maxTable > 0 ? 1.1 * maxTable : 1e-3;
    st.bridgePanel = run.hasBridge();
    // The largest pitch of the topmost pitching body (the car body's) as a
    // tilt of about 0.06 (3.4 degrees).
    const SpecimenDescription& d = st.specimen;
    int top = -1;
    for (int b = 0; b < d.numBodies(); ++b)
        if (d.bodies[size_t(b)].pitches &&
            (top < 0 || d.bodies[size_t(b)].level > d.bodies[size_t(top)].level))
            top = b;
    if (top >= 0) {
        double pitch = 0;
        for (double theta : run.column("theta_" + d.bodies[size_t(top)].name))
            pitch = std::max(pitch, std::abs(theta));
        st.pitchExaggeration = autoPitchExaggeration(pitch);
    }
    if (st.bridgePanel) {
        st.bridge = run.bridge();
        st.maxMidspan = run.maxMidspanDeflection();
        const auto xv = run.column("x_vehicle");
        double lo = 0, hi = st.bridge.totalLength();
        for (double x : xv) {
            lo = std::min(lo, x);
            hi = std::max(hi, x);
        }
        st.pathStart = lo - 2;
        st.pathEnd = hi + 2;
    }
    return st;
}

FrameRenderer::FrameRenderer(SceneStyle style, int width, int height, int supersample)
    : m_drawer(std::move(style)), m_width(width), m_height(height), m_supersample(std::max(1, supersample)) {
    m_context = createOffscreenContext(width * m_supersample, height * m_supersample);
}

Image FrameRenderer::renderSupersampled(const SceneState& state) {
    if (!m_context->makeCurrent()) throw std::runtime_error("cannot make the off-screen context current");
    m_drawer.draw(state, m_context->width(), m_context->height());
    return m_context->readPixels();
}

Image FrameRenderer::render(const SceneState& state) {
    return downsample(renderSupersampled(state), m_supersample);
}

std::string frameFileName(int index) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%05d.png", index);
    return name;
}

int writeFrames(const RunRecording& run, const FrameOptions& options, const std::string& outDir,
                const std::function<void(int, int)>& progress) {
    const auto times = frameTimes(run.startTime(), run.endTime(), options.fps);
    std::error_code ec;
    std::filesystem::create_directories(outDir, ec);
    if (!std::filesystem::is_directory(outDir)) throw std::runtime_error("cannot create " + outDir);
    // An earlier rendering's frames go first, so that a video never mixes two runs.
    static const std::regex frame("frame_[0-9]{5}\\.png");
    for (const auto& e : std::filesystem::directory_iterator(outDir, ec))
        if (e.is_regular_file() && std::regex_match(e.path().filename().string(), frame))
            std::filesystem::remove(e.path(), ec);
    SceneStyle style = sceneStyleFor(run, options.exaggeration);
    FrameRenderer renderer(style, options.width, options.height, options.supersample);
    const int n = int(times.size());
    std::future<void> pending;  // reduction and PNG of the previous frame
    for (int k = 0; k < n; ++k) {
        Image big = renderer.renderSupersampled(run.stateAt(times[size_t(k)], style.traceWindow));
        if (pending.valid()) {
            pending.get();  // rethrows a failed write
            if (progress) progress(k, n);
        }
        const std::string path = outDir + "/" + frameFileName(k);
        const int factor = renderer.supersample();
        pending = std::async(std::launch::async, [path, factor, image = std::move(big)] {
            writePng(path, downsample(image, factor));
        });
    }
    if (pending.valid()) {
        pending.get();
        if (progress) progress(n, n);
    }
    return n;
}

}  // namespace vrths
