#pragma once
// SceneDrawer: draws one animation frame into the current OpenGL context
// (legacy fixed-function GL, pixel coordinates, origin bottom left).
//
// Table panel (side view, not to scale; heights in display metres): the
// foundation, each table's actuator cylinder (fixed), its piston rod and
// platen (x_table_j), the wheel sets on their platens, each body of the
// specimen on the elements under it (zig-zag spring and dashpot), placed
// from the specimen's description (SpecimenSketch.h: the quarter vehicle's
// chain stacked over its wheel set, the car's bogies and body along it,
// front to the right, the direction of travel); everything displaced by
// exaggeration * x, a point of a body by exaggeration * (x + xi theta) (or
// tilted by pitchExaggeration * theta); a dashed red ghost of each platen
// at x_ref_j; a scale bar; a trace of table 1's x_ref and x_table over the
// last seconds.
// Bridge panel (vehicle-bridge runs): each span's deflected shape drawn as
// a half sine scaled by its recorded midspan deflection (a display
// approximation: timeseries.csv keeps only the midspans), the piers, a
// wheel at each wheel set (axle 1 at x_vehicle, the others at their offsets
// behind it) riding on the track under it, a sketch of the bodies over
// them, axle 1's path so far, and F_I.
// The header shows the command, the controller, the time and the factors.

#include <string>
#include <vector>

#include "Scene.h"
#include "SpecimenSketch.h"

namespace vrths {

/// A rectangle in frame pixels, origin bottom left (OpenGL's convention).
struct PixelRect {
    double x = 0, y = 0, w = 0, h = 0;
    /// Top row in image coordinates (top left origin, as Image stores rows).
    int imageTop(int frameHeight) const { return int(frameHeight - (y + h)); }
};

/// Where the panels of a frame are.
struct SceneLayout {
    PixelRect header;   ///< title lines
    PixelRect table;    ///< the table and its specimen
    PixelRect trace;    ///< x_ref and x_table over the last seconds
    PixelRect bridge;   ///< bridge panel (zero size without one)
    double unit = 1;    ///< pixels per reference pixel of a 1280 x 720 frame
    int fontScale = 2;  ///< screen pixels per font pixel
};

/// The layout of a frame; with a bridge panel the header has three lines
/// (the title, the table's factors, the bridge's), else two.
SceneLayout computeSceneLayout(int width, int height, bool bridgePanel);

/// The header's text: the title line (the time right-aligned on it) and one
/// line per group of factors, each drawn from the left margin.
struct HeaderText {
    std::string title, time;
    std::vector<std::string> lines;
};

class SceneDrawer {
public:
    explicit SceneDrawer(SceneStyle style);
    const SceneStyle& style() const { return m_style; }
    /// The bridge deflection factor used (style's, or the automatic one).
    double bridgeExaggeration(int width, int height) const;
    /// What the header shows at state s in a width x height frame.
    HeaderText headerText(const SceneState& s, int width, int height) const;
    /// Clears and draws the whole frame of width x height pixels.
    void draw(const SceneState& state, int width, int height) const;

private:
    void drawHeader(const SceneState& s, const SceneLayout& L, int width, int height) const;
    void drawTable(const SceneState& s, const SceneLayout& L) const;
    void drawTrace(const SceneState& s, const SceneLayout& L) const;
    void drawBridge(const SceneState& s, const SceneLayout& L, double bridgeFactor) const;

    SceneStyle m_style;
    SpecimenSketch m_sketch;  ///< where the table panel draws the specimen
};

}  // namespace vrths
