#include "Plot.h"

#include <plplot.h>

#include <algorithm>
#include <cmath>
#include <regex>
#include <stdexcept>

#include "models/Config.h"
#include "models/Numbers.h"

namespace vrths {

namespace {

bool finite(double v) { return std::isfinite(v); }

/// Peak-preserving decimation: the min and max of each of `buckets` slices.
void decimate(const std::vector<double>& x, const std::vector<double>& y, std::vector<PLFLT>& ox,
              std::vector<PLFLT>& oy, size_t maxPoints) {
    const size_t n = std::min(x.size(), y.size());
    ox.clear();
    oy.clear();
    if (n <= maxPoints) {
        ox.assign(x.begin(), x.begin() + long(n));
        oy.assign(y.begin(), y.begin() + long(n));
        return;
    }
    const size_t buckets = maxPoints / 2;
    for (size_t b = 0; b < buckets; ++b) {
        const size_t a = b * n / buckets, e = std::max(a + 1, (b + 1) * n / buckets);
        size_t lo = a, hi = a;
        for (size_t i = a; i < e; ++i) {
            if (y[i] < y[lo]) lo = i;
            if (y[i] > y[hi]) hi = i;
        }
        const size_t first = std::min(lo, hi), second = std::max(lo, hi);
        ox.push_back(x[first]);
        oy.push_back(y[first]);
        if (second != first) {
            ox.push_back(x[second]);
            oy.push_back(y[second]);
        }
    }
}

struct Range {
    double lo = std::numeric_limits<double>::infinity(), hi = -std::numeric_limits<double>::infinity();
    void add(double v) {
        if (!finite(v)) return;
        lo = std::min(lo, v);
        hi = std::max(hi, v);
    }
    bool valid() const { return lo <= hi; }
};

/// Data range of the axes (x in plot units: log10 for logX), padded in y.
void axesRange(const Axes& a, double& x0, double& x1, double& y0, double& y1) {
    Range rx, ry;
    const bool fixedX = finite(a.xMin) && finite(a.xMax);
    for (const auto& c : a.curves)
        for (size_t i = 0; i < std::min(c.x.size(), c.y.size()); ++i) {
            if (fixedX && (c.x[i] < a.xMin || c.x[i] > a.xMax)) continue;
            if (a.logX && !(c.x[i] > 0)) continue;
            if (a.logY && !(c.y[i] > 0)) continue;
            rx.add(c.x[i]);
            ry.add(a.logY ? std::log10(c.y[i]) : c.y[i]);
        }
    x0 = finite(a.xMin) ? a.xMin : rx.valid() ? rx.lo : 0.0;
    x1 = finite(a.xMax) ? a.xMax : rx.valid() ? rx.hi : 1.0;
    if (a.logX) {
        x0 = std::log10(std::max(x0, 1e-12));
        x1 = std::log10(std::max(x1, 1e-12));
    }
    if (!(x1 > x0)) x1 = x0 + 1;
    const double pad = ry.valid() ? 0.06 * std::max(ry.hi - ry.lo, 1e-12) : 1.0;
    const auto plotY = [&](double y) { return a.logY ? std::log10(std::max(y, 1e-300)) : y; };
    y0 = finite(a.yMin) ? plotY(a.yMin) : ry.valid() ? ry.lo - pad : -1.0;
    y1 = finite(a.yMax) ? plotY(a.yMax) : ry.valid() ? ry.hi + pad : 1.0;
    if (!(y1 > y0)) {
        y0 -= 1;
        y1 += 1;
    }
}

PLINT lineStyle(LineStyle s) {
    switch (s) {
        case LineStyle::Dashed:
            return 3;
        case LineStyle::Dotted:
            return 8;
        default:
            return 1;
    }
}

PLINT legendPosition(LegendPlace p) {
    switch (p) {
        case LegendPlace::TopLeft:
            return PL_POSITION_TOP | PL_POSITION_LEFT | PL_POSITION_INSIDE;
        case LegendPlace::BottomRight:
            return PL_POSITION_BOTTOM | PL_POSITION_RIGHT | PL_POSITION_INSIDE;
        case LegendPlace::BottomLeft:
            return PL_POSITION_BOTTOM | PL_POSITION_LEFT | PL_POSITION_INSIDE;
        case LegendPlace::TopRight:
            return PL_POSITION_TOP | PL_POSITION_RIGHT | PL_POSITION_INSIDE;
        default:  // Outside: right of the axes, centred on its height
            return PL_POSITION_RIGHT | PL_POSITION_OUTSIDE;
    }
}

// Colour map 0 slots: 0 background, 1 ink, 2 grid, 3.. curves.
constexpr double kLegendSample = 0.06;  // line sample length [fraction of the viewport width]
constexpr PLINT kInk = 1, kGridColor = 2, kFirstCurve = 3, kCurveSlots = 32;

void drawAxes(const Axes& a, double charScale) {
    double x0, x1, y0, y1;
    axesRange(a, x0, x1, y0, y1);
    plvpor(a.left, a.right, a.bottom, a.top);
    plwind(x0, x1, y0, y1);
    const std::string xopt = a.logX ? "l" : "", yopt = a.logY ? "l" : "";
    plwidth(0.5);
    plcol0(kGridColor);
    pllsty(1);
    plbox(("g" + xopt).c_str(), 0, 0, ("g" + yopt).c_str(), 0, 0);
    plwidth(1.0);
    plcol0(kInk);
    if (a.xTicks.empty()) {
        plbox(("bcnst" + xopt).c_str(), 0, 0, ("bcnstv" + yopt).c_str(), 0, 0);
        pllab(a.xLabel.c_str(), a.yLabel.c_str(), a.title.c_str());
    } else {
        // The words under their places (plmtex: distances in character
        // heights below the viewport, positions as fractions of its width).
        plbox(("bc" + xopt).c_str(), 0, 0, ("bcnstv" + yopt).c_str(), 0, 0);
        int rows = 0;
        for (const auto& t : a.xTicks) {
            const double x = a.logX ? std::log10(std::max(t.x, 1e-300)) : t.x;
            if (x < x0 || x > x1) continue;
            plmtex("b", 1.5 + 1.6 * t.row, (x - x0) / (x1 - x0), 0.5, t.text.c_str());
            rows = std::max(rows, t.row + 1);
        }
        plmtex("b", 1.5 + 1.6 * rows + 0.2, 0.5, 0.5, a.xLabel.c_str());
        pllab("", a.yLabel.c_str(), a.title.c_str());
    }

    std::vector<PLFLT> px, py;
    std::vector<PLINT> opts, colors, styles;
    std::vector<PLFLT> widths;
    std::vector<const char*> texts;
    std::vector<PLINT> textColors;
    for (size_t i = 0; i < a.curves.size(); ++i) {
        const Curve& c = a.curves[i];
        const PLINT slot = kFirstCurve + PLINT(i % kCurveSlots);
        plscol0(slot, c.color.r, c.color.g, c.color.b);
        std::vector<double> xs = c.x;
        if (a.logX)
            for (double& v : xs) v = v > 0 ? std::log10(v) : std::numeric_limits<double>::quiet_NaN();
        std::vector<double> ys = c.y;
        if (a.logY)
            for (double& v : ys) v = v > 0 ? std::log10(v) : std::numeric_limits<double>::quiet_NaN();
        decimate(xs, ys, px, py, 4000);
        // Drop non-finite points (log of 0): split the line there.
        std::vector<PLFLT> sx, sy;
        plcol0(slot);
        plwidth(c.width);
        pllsty(lineStyle(c.style));
        auto flush = [&] {
            if (sx.size() >= 2) plline(PLINT(sx.size()), sx.data(), sy.data());
            sx.clear();
            sy.clear();
        };
        for (size_t k = 0; k < px.size(); ++k) {
            if (finite(px[k]) && finite(py[k])) {
                sx.push_back(px[k]);
                sy.push_back(py[k]);
            } else {
                flush();
            }
        }
        flush();
        if (!c.label.empty()) {
            opts.push_back(PL_LEGEND_LINE);
            colors.push_back(slot);
            styles.push_back(lineStyle(c.style));
            widths.push_back(c.width);
            texts.push_back(c.label.c_str());
            textColors.push_back(kInk);
        }
    }
    pllsty(1);
    plwidth(1.0);
    if (a.legend != LegendPlace::None && !texts.empty()) {
        PLFLT w = 0, h = 0;
        const bool outside = a.legend == LegendPlace::Outside;
        pllegend(&w, &h, PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX, legendPosition(a.legend),
                 outside ? 0.01 : 0.015, outside ? 0.0 : 0.03, kLegendSample, 0, kInk, 1, 0, 0,
                 PLINT(texts.size()), opts.data(), 1.0, charScale, 2.0, 0.0, textColors.data(), texts.data(),
                 nullptr, nullptr, nullptr, nullptr, colors.data(), styles.data(), widths.data(), nullptr,
                 nullptr, nullptr, nullptr);
    }
}

std::string extension(const std::string& path) {
    const auto dot = path.find_last_of('.');
    return dot == std::string::npos ? "" : path.substr(dot + 1);
}

}  // namespace

/// Visible characters of a PLplot string (escapes such as #d, #u dropped).
static size_t visibleLength(const std::string& s) {
    size_t n = 0;
    for (size_t i = 0; i < s.size(); ++i) {
        if (s[i] == '#' && i + 1 < s.size()) {
            ++i;
            continue;
        }
        ++n;
    }
    return n;
}

void stackAxes(Figure& f) {
    const size_t n = f.axes.size();
    if (n == 0) return;
    // Margins in pixels of the page: room for the title above and the x label below each axes.
    const double W = std::max(100, f.width), H = std::max(100, f.height);
    // Words under the x axis on more than one row (Axes::xTicks) need a line each.
    int tickRows = 1;
    for (const auto& a : f.axes)
        for (const auto& t : a.xTicks) tickRows = std::max(tickRows, t.row + 1);
    const double extra = 22.0 * double(tickRows - 1);
    const double top = 1.0 - 40.0 / H, bottom = (56.0 + extra) / H, gap = (100.0 + extra) / H;
    const double h = (top - bottom - gap * double(n - 1)) / double(n);
    const double left = std::min(0.2, 90.0 / W);
    // Outside legends: the widest label (~8.5 px a character at 13 px text)
    // plus the line sample and padding; every axes narrows alike so the
    // time axes line up.
    double legendPx = 0;
    for (const auto& a : f.axes) {
        if (a.legend != LegendPlace::Outside) continue;
        for (const auto& c : a.curves)
            if (!c.label.empty()) legendPx = std::max(legendPx, 8.5 * double(visibleLength(c.label)) + 80.0);
    }
    const double right = legendPx > 0 ? std::max(left + 0.3, 1.0 - (legendPx + 24.0) / W) : 1.0 - 24.0 / W;
    for (size_t i = 0; i < n; ++i) {
        Axes& a = f.axes[i];
        a.left = left;
        a.right = right;
        a.top = top - double(i) * (h + gap);
        a.bottom = a.top - h;
    }
}

void parseFigureSize(const std::string& value, int& width, int& height) {
    static const std::regex pattern("([0-9]{1,5})x([0-9]{1,5})");
    std::smatch m;
    if (!std::regex_match(value, m, pattern))
        throw ConfigError("size", value, "must be WIDTHxHEIGHT in pixels, e.g. 1280x720");
    width = int(*readInteger(m[1].str()));  // 1-5 digits (the pattern)
    height = int(*readInteger(m[2].str()));
    if (width < 16 || height < 16 || width > 8192 || height > 8192)
        throw ConfigError("size", value, "width and height must be 16..8192 pixels");
}

void resizeFigure(Figure& f, int width, int height) {
    if (width <= 0 && height <= 0) return;
    f.width = width;
    f.height = height;
    stackAxes(f);
}

std::vector<std::string> plotDevices() {
    // plgDevs fills caller-owned arrays; n is their capacity on input.
    std::vector<const char*> menuStore(128, nullptr), nameStore(128, nullptr);
    const char** menu = menuStore.data();
    const char** names = nameStore.data();
    PLINT n = PLINT(menuStore.size());
    plgDevs(&menu, &names, &n);
    std::vector<std::string> out;
    for (PLINT i = 0; i < n; ++i) out.push_back(names[i]);
    return out;
}

void writeFigure(const Figure& f, const std::string& path) {
    const std::string ext = extension(path);
    const std::string device = ext == "png" ? "pngcairo" : ext == "svg" ? "svg" : "";
    if (device.empty()) throw std::runtime_error("writeFigure: " + path + " is neither .png nor .svg");
    const auto devices = plotDevices();
    if (std::find(devices.begin(), devices.end(), device) == devices.end())
        throw std::runtime_error("PLplot has no '" + device + "' device (install plplot-driver-cairo)");
    PLINT stream = 0;
    plmkstrm(&stream);
    plsdev(device.c_str());
    plsfnam(path.c_str());
    plspage(0, 0, f.width, f.height, 0, 0);
    plscolbg(255, 255, 255);
    plscmap0n(kFirstCurve + kCurveSlots);
    plscol0(kInk, 20, 20, 20);
    plscol0(kGridColor, 215, 215, 215);
    plinit();
    pladv(0);
    // PLplot scales text with the square root of the page area: undo that so
    // text keeps the size it has at 1000 x 600 (about 13 px capitals).
    const double charScale = 0.8 * std::sqrt(600000.0 / (double(f.width) * double(f.height)));
    plschr(0, charScale);
    for (const auto& a : f.axes) drawAxes(a, charScale);
    plend1();
}

std::vector<std::string> writeFigureFiles(const Figure& f, const std::string& basePath) {
    const std::vector<std::string> paths{basePath + ".png", basePath + ".svg"};
    for (const auto& p : paths) writeFigure(f, p);
    return paths;
}

Rgb seriesColor(const std::string& name, int index) {
    if (name == "reference" || name == "x_ref" || name == "standard") return {0, 0, 0};
    if (name == "none") return {140, 140, 140};
    if (name == "outer") return {230, 120, 20};
    if (name == "drc") return {30, 90, 200};
    if (name == "dob") return {20, 150, 70};
    static const Rgb palette[] = {{200, 40, 40}, {140, 60, 170}, {20, 160, 170}, {170, 120, 40},
                                  {90, 90, 200}, {200, 80, 150}, {60, 120, 60},  {120, 120, 120}};
    return palette[size_t(index) % 8];
}

}  // namespace vrths
