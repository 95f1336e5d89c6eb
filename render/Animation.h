#pragma once
// Animation of a recorded run: frame instants, the style derived from the
// run, and a FrameRenderer that draws frames off screen and returns Images.
//
// Frames are at t_k = t_0 + k / fps, k = 0 .. floor((t_end - t_0) fps + 1e-9):
// the first at the first sample (t = 0), one per 1/fps of simulated time;
// the series is interpolated linearly between samples.

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "Image.h"
#include "OffscreenContext.h"
#include "RunRecording.h"
#include "SceneDrawer.h"

namespace vrths {

struct FrameOptions {
    int width = 1280;         ///< frame width [px]
    int height = 720;         ///< frame height [px]
    double fps = 30;          ///< frames per second of simulated time [1/s]
    double exaggeration = 0;  ///< table displacement factor [-]; 0 = automatic (autoExaggeration)
    int supersample = 2;      ///< anti-aliasing: draw at this multiple of the size, box-filter down
};

/// Frame instants over [start, end] at fps (see the header comment) [s].
std::vector<double> frameTimes(double start, double end, double fps);

/// The automatic table-panel factor: `displacement` drawn as 0.25 display
/// metres (the panel is about 4.5 display metres tall), rounded down to 1, 2
/// or 5 x 10^k. sceneStyleFor passes max(max |x_ref|, max |x_table|,
/// max |x_mass| / 2): 20 for the default 5 mm chirp with a resonating car
/// body, 50 for the bare table.
double autoExaggeration(double displacement);

/// The car's automatic pitch factor (SceneStyle::pitchExaggeration): the
/// run's largest |theta_carbody| drawn as a tilt of 0.06, rounded down to 1,
/// 2 or 5 x 10^k as autoExaggeration; 0 (the displacements' factor) for a
/// car that does not pitch.
double autoPitchExaggeration(double pitch);
/// The style of a run's frames (names, bridge geometry, factors; the car's).
SceneStyle sceneStyleFor(const RunRecording& run, double exaggeration);

class FrameRenderer {
public:
    /// Makes the off-screen context (width x height x supersample^2 pixels).
    FrameRenderer(SceneStyle style, int width, int height, int supersample = 2);
    const SceneDrawer& drawer() const { return m_drawer; }
    /// Draws one frame of `width` x `height` pixels.
    Image render(const SceneState& state);
    /// The frame before the anti-aliasing reduction (supersample times larger);
    /// downsample(renderSupersampled(s), supersample()) == render(s).
    Image renderSupersampled(const SceneState& state);
    int supersample() const { return m_supersample; }
    std::string renderer() const { return m_context->renderer(); }

private:
    SceneDrawer m_drawer;
    int m_width, m_height, m_supersample;
    std::unique_ptr<OffscreenContext> m_context;
};

/// Writes frame_00000.png ... of the run into outDir (created; the
/// frame_NNNNN.png an earlier rendering left there removed first), calling
/// progress(done, total) after each frame. Returns the number of frames.
/// Frame k's reduction and PNG encoding overlap the drawing of frame k+1.
int writeFrames(const RunRecording& run, const FrameOptions& options, const std::string& outDir,
                const std::function<void(int, int)>& progress = {});

/// "frame_00042.png"
std::string frameFileName(int index);

}  // namespace vrths
