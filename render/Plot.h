#pragma once
// Figures as plain data (axes, curves, labels, legends) written to PNG and
// SVG with PLplot (Debian libplplot-dev + plplot-driver-cairo): `.png` uses
// the pngcairo device, `.svg` PLplot's own svg device (text stays text, so
// legends can be searched in the file). Builders in Figures.h make the
// Figures; writeFigure is the only code that talks to PLplot.

#include <limits>
#include <string>
#include <vector>

namespace vrths {

struct Rgb {
    int r = 0, g = 0, b = 0;  ///< 0..255
};

enum class LineStyle { Solid, Dashed, Dotted };

struct Curve {
    std::string label;      ///< legend text ("" = not in the legend)
    std::vector<double> x;  ///< in the axes' units
    std::vector<double> y;
    Rgb color;
    LineStyle style = LineStyle::Solid;
    double width = 1.4;  ///< line width [PLplot width units, ~px at 90 dpi]
};

/// Where the legend goes: Outside = to the right of the axes (stackAxes
/// narrows every axes of the figure alike to make room), or inside a corner.
enum class LegendPlace { Outside, TopRight, TopLeft, BottomRight, BottomLeft, None };

struct Axes {
    std::string title;   ///< above the axes
    std::string xLabel;  ///< with its unit, e.g. "time t [s]"
    std::string yLabel;
    std::vector<Curve> curves;
    bool logX = false;                                       ///< logarithmic frequency axis
    bool logY = false;                                       ///< logarithmic y axis (errors over decades)
    double xMin = std::numeric_limits<double>::quiet_NaN();  ///< NaN = from the data
    double xMax = std::numeric_limits<double>::quiet_NaN();
    double yMin = std::numeric_limits<double>::quiet_NaN();
    double yMax = std::numeric_limits<double>::quiet_NaN();
    LegendPlace legend = LegendPlace::Outside;
    /// Words in place of the x axis's numbers: each text centred under its
    /// x, on the line of the numbers (row 0) or the one below it (row 1);
    /// the x label then goes on the line below those. Empty: the numbers.
    struct XTick {
        double x = 0;
        std::string text;
        int row = 0;
    };
    std::vector<XTick> xTicks;
    /// Viewport in normalized page coordinates (set by stackAxes).
    double left = 0.1, right = 0.95, bottom = 0.1, top = 0.9;
};

struct Figure {
    int width = 1000;  ///< [px] (PNG), [pt] (SVG)
    int height = 600;
    std::vector<Axes> axes;
};

/// Places the axes of f one above the other (first on top), leaving room
/// on the right for the widest outside legend.
void stackAxes(Figure& f);
/// Sets f's size [px] and places its axes again (stackAxes); width and
/// height 0 keep the figure's own size.
void resizeFigure(Figure& f, int width, int height);
/// "1280x720" -> width, height [px], each 16..8192 (the --size option and
/// Python's size=); ConfigError on key "size" otherwise.
void parseFigureSize(const std::string& value, int& width, int& height);

/// Writes f to path; the device follows the extension (.png or .svg).
/// Curves longer than 4000 points are drawn min/max-decimated (peaks kept).
/// Throws std::runtime_error (unknown extension, missing PLplot device).
void writeFigure(const Figure& f, const std::string& path);

/// Writes basePath.png and basePath.svg; returns both paths.
std::vector<std::string> writeFigureFiles(const Figure& f, const std::string& basePath);

/// PLplot's output devices on this machine (e.g. pngcairo, svg).
std::vector<std::string> plotDevices();

/// The colour of a series, fixed per name so every figure agrees:
/// reference/standard black, none grey, outer orange, drc blue, dob green;
/// other names cycle through a palette by `index`.
Rgb seriesColor(const std::string& name, int index = 0);

}  // namespace vrths
