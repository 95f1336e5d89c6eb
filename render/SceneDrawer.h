#pragma once
// SceneDrawer: draws one animation frame into the current OpenGL context
// (legacy fixed-function GL, pixel coordinates, origin bottom left).
//
// Table panel (side view, not to scale; heights in display metres): the
// foundation and the actuator cylinder (fixed), its piston rod and the platen
// (x_table), the wheel set welded on the platen, each sprung mass as a solid
// on its suspension (zig-zag spring and dashpot, left and right), all
// displaced by exaggeration * x; a dashed red ghost of the platen at x_ref;
// a scale bar; a trace of x_ref and x_table over the last seconds.
// Bridge panel (vehicle-bridge runs): each span's deflected shape drawn as
// a half sine scaled by its recorded midspan deflection (a display
// approximation: timeseries.csv keeps only the midspans), the piers, the
// wheel at x_vehicle riding on the track y_ref under it (the table's
// reference), its path so far, and F_I.
// The car (SceneStyle::carTables > 0) replaces the table panel's chain: its
// 1, 2 or 4 tables side by side, each with its actuator, platen and ghost,
// a wheel set at each axle, the two bogies on their primary suspensions and
// the car body on the secondary, front (bogie 1) to the right, the direction
// of travel. Lengths along the car are not to scale; each point of a body is
// displaced by exaggeration * (x + xi theta) at its true distance xi from the
// body's centre, so the bodies' pitch shows at the same factor as the tables.
// The header shows the command, the controller, the time and the factors.

#include <string>
#include <vector>

#include "Scene.h"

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
    explicit SceneDrawer(SceneStyle style) : m_style(std::move(style)) {}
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
    void drawCar(const SceneState& s, const SceneLayout& L) const;
    void drawTrace(const SceneState& s, const SceneLayout& L) const;
    void drawBridge(const SceneState& s, const SceneLayout& L, double bridgeFactor) const;

    SceneStyle m_style;
};

}  // namespace vrths
