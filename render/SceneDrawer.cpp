#include "SceneDrawer.h"

#include <GL/gl.h>

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "BitmapFont.h"

namespace vrths {

namespace {

constexpr double kPi = 3.14159265358979323846;

struct Color {
    float r, g, b, a;
};

// Palette (RGBA 0..1).
constexpr Color kBackground{0.965f, 0.968f, 0.972f, 1};
constexpr Color kInk{0.10f, 0.11f, 0.13f, 1};
constexpr Color kMuted{0.45f, 0.47f, 0.50f, 1};
constexpr Color kGrid{0.80f, 0.81f, 0.83f, 1};
constexpr Color kPanel{1.0f, 1.0f, 1.0f, 1};
constexpr Color kFoundation{0.62f, 0.62f, 0.60f, 1};
constexpr Color kSteel{0.55f, 0.59f, 0.64f, 1};
constexpr Color kSteelDark{0.36f, 0.39f, 0.44f, 1};
constexpr Color kRod{0.80f, 0.82f, 0.85f, 1};
constexpr Color kPlaten{0.20f, 0.30f, 0.46f, 1};
constexpr Color kWheel{0.18f, 0.18f, 0.20f, 1};
constexpr Color kWheelRim{0.42f, 0.42f, 0.45f, 1};
constexpr Color kReference{0.85f, 0.15f, 0.15f, 1};
constexpr Color kReferenceFill{0.85f, 0.15f, 0.15f, 0.18f};
constexpr Color kTableTrace{0.12f, 0.35f, 0.80f, 1};
constexpr Color kGirder{0.30f, 0.42f, 0.58f, 1};
constexpr Color kSky{0.93f, 0.95f, 0.98f, 1};
constexpr Color kMassColors[] = {
    {0.86f, 0.55f, 0.20f, 1}, {0.18f, 0.55f, 0.60f, 1}, {0.55f, 0.40f, 0.70f, 1}, {0.45f, 0.62f, 0.25f, 1}};

std::string format(const char* fmt, ...) {
    char buf[256];
    va_list ap;
    va_start(ap, fmt);
    std::vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    return buf;
}

/// Largest 1, 2 or 5 x 10^k not above x (x > 0).
double niceFloor(double x) {
    const double p = std::pow(10.0, std::floor(std::log10(x)));
    const double m = x / p;
    return (m >= 5 ? 5 : m >= 2 ? 2 : 1) * p;
}

std::string lengthLabel(double metres) {
    if (metres >= 1e-3) return format("%.3g mm", metres * 1e3);
    return format("%.3g um", metres * 1e6);
}

// ------------------------------------------------------------ primitives

void color(const Color& c) { glColor4f(c.r, c.g, c.b, c.a); }

void fillRect(double x0, double y0, double x1, double y1) {
    glBegin(GL_QUADS);
    glVertex2d(x0, y0);
    glVertex2d(x1, y0);
    glVertex2d(x1, y1);
    glVertex2d(x0, y1);
    glEnd();
}

void strokeRect(double x0, double y0, double x1, double y1, double width) {
    glLineWidth(float(width));
    glBegin(GL_LINE_LOOP);
    glVertex2d(x0, y0);
    glVertex2d(x1, y0);
    glVertex2d(x1, y1);
    glVertex2d(x0, y1);
    glEnd();
}

void line(double x0, double y0, double x1, double y1, double width) {
    glLineWidth(float(width));
    glBegin(GL_LINES);
    glVertex2d(x0, y0);
    glVertex2d(x1, y1);
    glEnd();
}

void polyline(const std::vector<std::pair<double, double>>& pts, double width) {
    if (pts.size() < 2) return;
    glLineWidth(float(width));
    glBegin(GL_LINE_STRIP);
    for (const auto& p : pts) glVertex2d(p.first, p.second);
    glEnd();
}

void fillCircle(double cx, double cy, double r) {
    glBegin(GL_TRIANGLE_FAN);
    glVertex2d(cx, cy);
    for (int i = 0; i <= 64; ++i)
        glVertex2d(cx + r * std::cos(2 * kPi * i / 64), cy + r * std::sin(2 * kPi * i / 64));
    glEnd();
}

void dashes(bool on, int factor = 3) {
    if (on) {
        glEnable(GL_LINE_STIPPLE);
        glLineStipple(factor, 0x0F0F);
    } else {
        glDisable(GL_LINE_STIPPLE);
    }
}

/// Bottom of a text cell whose capitals are centred on yc (rows 0-6 of the
/// glyph span 3..10 font pixels above the cell bottom).
double centredTextY(double yc, int scale) { return yc - 6.5 * scale; }

/// Text with the bottom left of its first cell at (x, y).
void text(double x, double y, const std::string& s, int scale) {
    glBegin(GL_QUADS);
    for (size_t i = 0; i < s.size(); ++i) {
        const Glyph& g = glyph(s[i]);
        const double cx = std::round(x) + double(i) * kCellWidth * scale;
        for (int r = 0; r < kGlyphRows; ++r)
            for (int c = 0; c < kGlyphColumns; ++c) {
                if (!(g[size_t(r)] & (1u << (kGlyphColumns - 1 - c)))) continue;
                const double px = cx + c * scale, py = std::round(y) + (kCellHeight - 1 - r) * scale;
                glVertex2d(px, py);
                glVertex2d(px + scale, py);
                glVertex2d(px + scale, py + scale);
                glVertex2d(px, py + scale);
            }
    }
    glEnd();
}

/// Zig-zag spring between (x, y0) and (x, y1): straight leads, 6 coils.
void spring(double x, double y0, double y1, double halfWidth, double width) {
    const double lead = 0.15 * (y1 - y0);
    std::vector<std::pair<double, double>> p{{x, y0}, {x, y0 + lead}};
    const int n = 12;
    for (int i = 1; i < n; ++i)
        p.push_back({x + (i % 2 ? -halfWidth : halfWidth), y0 + lead + (y1 - y0 - 2 * lead) * i / n});
    p.push_back({x, y1 - lead});
    p.push_back({x, y1});
    polyline(p, width);
}

/// Dashpot between (x, y0) (cylinder) and (x, y1) (piston rod).
void damper(double x, double y0, double y1, double halfWidth, double width, double fixedCylinder) {
    const double c0 = y0 + 0.12 * fixedCylinder, c1 = y0 + 0.75 * fixedCylinder;
    line(x, y0, x, c0, width);
    // Open-topped cylinder.
    glLineWidth(float(width));
    glBegin(GL_LINE_STRIP);
    glVertex2d(x - halfWidth, c1);
    glVertex2d(x - halfWidth, c0);
    glVertex2d(x + halfWidth, c0);
    glVertex2d(x + halfWidth, c1);
    glEnd();
    // Piston at a fixed distance below the upper attachment.
    const double piston = std::max(c0 + 0.05 * fixedCylinder, y1 - 0.55 * fixedCylinder);
    line(x - 0.75 * halfWidth, piston, x + 0.75 * halfWidth, piston, 2 * width);
    line(x, piston, x, y1, width);
}

/// Display-metre to pixel map of the table panel.
struct TableView {
    double cx = 0, y0 = 0, s = 1;  // centre x [px], y of display 0 [px], px per display metre
    double X(double x) const { return cx + x * s; }
    double Y(double y) const { return y0 + y * s; }
};

// Table-panel geometry [display m].
constexpr double kPlatenRest = 1.10;  // platen bottom at rest
constexpr double kPlatenThick = 0.20;
constexpr double kRailHeight = 0.06;
constexpr double kWheelRadius = 0.32;
constexpr double kSuspension = 0.55;  // suspension length at rest

struct MassShape {
    double width, height;
};

std::vector<MassShape> massShapes(size_t n) {
    std::vector<MassShape> m;
    for (size_t i = 0; i < n; ++i) {
        if (n == 1)
            m.push_back({2.4, 0.6});
        else if (i + 1 == n)
            m.push_back({3.0, 0.8});  // car body
        else
            m.push_back({1.8, 0.35});  // bogie-like
    }
    return m;
}

}  // namespace

SceneLayout computeSceneLayout(int width, int height, bool bridgePanel) {
    SceneLayout L;
    L.unit = std::min(width / 1280.0, height / 720.0);
    L.fontScale = std::max(1, int(std::lround(2 * L.unit)));
    const double m = 12 * L.unit;
    const int lines = bridgePanel ? 3 : 2;
    const double headerH = lines * kCellHeight * L.fontScale + (lines + 1) * m;
    L.header = {0, height - headerH, double(width), headerH};
    const double bodyTop = height - headerH, bodyH = bodyTop - m;
    double top = bodyTop, tableH = bodyH;
    if (bridgePanel) {
        tableH = 0.6 * bodyH;
        L.bridge = {m, m, width - 2 * m, bodyH - tableH - m};
    }
    const double bodyW = width - 2 * m;
    L.table = {m, top - tableH, 0.54 * bodyW, tableH};
    const double traceH = std::min(0.7 * tableH, 0.5 * bodyW);
    L.trace = {m + 0.58 * bodyW, top - tableH + 0.5 * (tableH - traceH), 0.42 * bodyW, traceH};
    return L;
}

double SceneDrawer::bridgeExaggeration(int width, int height) const {
    if (m_style.bridgeExaggeration > 0) return m_style.bridgeExaggeration;
    const SceneLayout L = computeSceneLayout(width, height, true);
    const double span = std::max(1.0, m_style.pathEnd - m_style.pathStart);
    const double pxPerMetre = (L.bridge.w - 40 * L.unit) / span;
    const double maxMid = m_style.maxMidspan > 0 ? m_style.maxMidspan : 1e-3;
    // The largest deflection is drawn as about a quarter of the panel height.
    return niceFloor(0.25 * L.bridge.h / (pxPerMetre * maxMid));
}

void SceneDrawer::draw(const SceneState& s, int width, int height) const {
    const SceneLayout L = computeSceneLayout(width, height, m_style.bridgePanel);
    glViewport(0, 0, width, height);
    glMatrixMode(GL_PROJECTION);
    glLoadIdentity();
    glOrtho(0, width, 0, height, -1, 1);
    glMatrixMode(GL_MODELVIEW);
    glLoadIdentity();
    glDisable(GL_DEPTH_TEST);
    glDisable(GL_CULL_FACE);
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    glEnable(GL_LINE_SMOOTH);
    glHint(GL_LINE_SMOOTH_HINT, GL_NICEST);
    glClearColor(kBackground.r, kBackground.g, kBackground.b, 1);
    glClear(GL_COLOR_BUFFER_BIT);

    drawHeader(s, L, width, height);
    drawTable(s, L);
    drawTrace(s, L);
    if (m_style.bridgePanel) drawBridge(s, L, bridgeExaggeration(width, height));
    glFlush();
}

HeaderText SceneDrawer::headerText(const SceneState& s, int width, int height) const {
    HeaderText h;
    h.title = "vrths " + m_style.command + "   controller: " + m_style.controller;
    h.time = format("t = %.3f s", s.t);
    h.lines.push_back(
        m_style.carTables > 0
            ? (m_style.pitchExaggeration > 0
                   ? format("displacements x %g, pitch x %g (not to scale), ghosts = x_ref",
                            m_style.exaggeration, m_style.pitchExaggeration)
                   : format("displacements x %g (x + xi theta; not to scale), ghosts = x_ref",
                            m_style.exaggeration))
            : format("table displacements x %g, ghost = reference x_ref", m_style.exaggeration));
    // A line of its own: beside the table's factors it does not fit 80-odd
    // characters, which is what a frame holds at every size (the font scales with it).
    if (m_style.bridgePanel)
        h.lines.push_back(
            format("bridge deflections x %g (half-sine display)", bridgeExaggeration(width, height)));
    return h;
}

void SceneDrawer::drawHeader(const SceneState& s, const SceneLayout& L, int width, int height) const {
    const int fs = L.fontScale;
    const double m = 12 * L.unit;
    const HeaderText h = headerText(s, width, height);
    double y = L.header.y + L.header.h - m - kCellHeight * fs;
    color(kInk);
    text(m, y, h.title, fs);
    text(width - m - textWidth(h.time, fs), y, h.time, fs);
    color(kMuted);
    for (const std::string& l : h.lines) {
        y -= kCellHeight * fs + 0.6 * m;
        text(m, y, l, fs);
    }
    color(kGrid);
    line(0, L.header.y, width, L.header.y, std::max(1.0, L.unit));
}

void SceneDrawer::drawTable(const SceneState& s, const SceneLayout& L) const {
    if (m_style.carTables > 0) {
        drawCar(s, L);
        return;
    }
    const PixelRect& P = L.table;
    const double u = L.unit;
    const int fs = L.fontScale;
    const double e = m_style.exaggeration;
    const size_t nMasses = m_style.massNames.size();
    const bool specimen = nMasses > 0;
    const auto shapes = massShapes(nMasses);

    // Display extents and the pixel map.
    const double wheelCentre = kPlatenRest + kPlatenThick + kRailHeight + kWheelRadius;
    double top = specimen ? wheelCentre + 0.06 : kPlatenRest + kPlatenThick;
    for (const auto& sh : shapes) top += kSuspension + sh.height;
    const double xMin = -2.6, xMax = 2.3, yMin = -0.05, yMax = top + 0.45;
    TableView V;
    V.s = std::min(P.w / (xMax - xMin), P.h / (yMax - yMin));
    V.cx = P.x + 0.5 * P.w - 0.5 * (xMax + xMin) * V.s;
    V.y0 = P.y + 0.5 * (P.h - (yMax - yMin) * V.s) - yMin * V.s;
    const double lw = 1.6 * u;

    // Foundation with hatching.
    color(kFoundation);
    fillRect(V.X(-1.7), V.Y(0), V.X(1.7), V.Y(0.2));
    color(kSteelDark);
    for (double x = -1.65; x < 1.5; x += 0.2) line(V.X(x), V.Y(0.02), V.X(x + 0.15), V.Y(0.18), u);

    // Rest level of the platen and the scale bar.
    const double dT = e * s.xTable;
    color(kMuted);
    dashes(true);
    line(V.X(-1.75), V.Y(kPlatenRest), V.X(1.75), V.Y(kPlatenRest), u);
    dashes(false);
    // Scale bar from the rest level up by `bar` of true displacement.
    const double bar = niceFloor(0.3 / e);  // [m]
    const double bx = V.X(-1.75);
    color(kInk);
    line(bx, V.Y(kPlatenRest), bx, V.Y(kPlatenRest + e * bar), lw);
    line(bx - 5 * u, V.Y(kPlatenRest), bx + 5 * u, V.Y(kPlatenRest), lw);
    line(bx - 5 * u, V.Y(kPlatenRest + e * bar), bx + 5 * u, V.Y(kPlatenRest + e * bar), lw);
    text(bx - 8 * u - textWidth("0", fs), centredTextY(V.Y(kPlatenRest), fs), "0", fs);
    const std::string barLabel = lengthLabel(bar);
    text(bx - 8 * u - textWidth(barLabel, fs), centredTextY(V.Y(kPlatenRest + e * bar), fs), barLabel, fs);

    // Actuator: piston rod (moves with the platen), then the fixed cylinder.
    color(kRod);
    fillRect(V.X(-0.07), V.Y(0.6), V.X(0.07), V.Y(kPlatenRest + dT));
    color(kSteel);
    fillRect(V.X(-0.28), V.Y(0.2), V.X(0.28), V.Y(0.85));
    color(kSteelDark);
    fillRect(V.X(-0.30), V.Y(0.80), V.X(0.30), V.Y(0.87));
    fillRect(V.X(-0.30), V.Y(0.20), V.X(0.30), V.Y(0.26));
    text(V.X(0.36), centredTextY(V.Y(0.52), fs), "actuator", fs);

    // Ghost of the platen at the reference position.
    const double dR = e * s.xRef;
    color(kReferenceFill);
    fillRect(V.X(-1.3), V.Y(kPlatenRest + dR), V.X(1.3), V.Y(kPlatenRest + kPlatenThick + dR));

    // Platen and wheel set (welded to it).
    color(kPlaten);
    fillRect(V.X(-1.3), V.Y(kPlatenRest + dT), V.X(1.3), V.Y(kPlatenRest + kPlatenThick + dT));
    color(kPanel);
    if (!specimen)
        text(V.X(-1.2), centredTextY(V.Y(kPlatenRest + 0.5 * kPlatenThick + dT), fs), "platen", fs);

    double lowerTop = kPlatenRest + kPlatenThick + dT;  // attachment of the next suspension [display m]
    double lowerHalf = 0.5;                             // half spacing of spring and damper [display m]
    if (specimen) {
        const double base = kPlatenRest + kPlatenThick + dT;
        color(kSteelDark);
        fillRect(V.X(-0.35), V.Y(base), V.X(0.35), V.Y(base + kRailHeight));
        const double cy = wheelCentre + dT;
        color(kWheelRim);
        fillCircle(V.X(0), V.Y(cy), kWheelRadius * V.s);
        color(kWheel);
        fillCircle(V.X(0), V.Y(cy), 0.85 * kWheelRadius * V.s);
        color(kSteelDark);
        fillRect(V.X(-0.62), V.Y(cy - 0.06), V.X(0.62), V.Y(cy + 0.06));  // axle and axle boxes
        color(kRod);
        fillCircle(V.X(0), V.Y(cy), 0.09 * V.s);
        color(kInk);
        text(V.X(0.72), centredTextY(V.Y(cy), fs), "wheel set", fs);
        lowerTop = cy + 0.06;
    }

    // Sprung masses on their suspensions.
    double restBase = specimen ? wheelCentre + 0.06 : kPlatenRest + kPlatenThick;
    for (size_t i = 0; i < nMasses; ++i) {
        const MassShape& sh = shapes[i];
        const double x = i < s.xMasses.size() ? s.xMasses[i] : 0.0;
        const double bottom = restBase + kSuspension + e * x;
        const double top = bottom + sh.height;
        const double half = std::min(lowerHalf, 0.5 * sh.width - 0.25);
        const double y1 = std::max(bottom, lowerTop + 0.05);
        color(kInk);
        spring(V.X(-half), V.Y(lowerTop), V.Y(y1), 0.09 * V.s, lw);
        damper(V.X(half), V.Y(lowerTop), V.Y(y1), 0.08 * V.s, lw, kSuspension * V.s);
        color(kMassColors[i % 4]);
        fillRect(V.X(-0.5 * sh.width), V.Y(bottom), V.X(0.5 * sh.width), V.Y(top));
        color(kInk);
        strokeRect(V.X(-0.5 * sh.width), V.Y(bottom), V.X(0.5 * sh.width), V.Y(top), u);
        color(kPanel);
        const std::string& name = m_style.massNames[i];
        text(V.X(0) - 0.5 * textWidth(name, fs), centredTextY(V.Y(bottom + 0.5 * sh.height), fs), name, fs);
        lowerTop = top;
        lowerHalf = 0.5 * sh.width - 0.3;
        restBase += kSuspension + sh.height;
    }

    // Ghost outline and marker on top of everything.
    color(kReference);
    dashes(true);
    strokeRect(V.X(-1.3), V.Y(kPlatenRest + dR), V.X(1.3), V.Y(kPlatenRest + kPlatenThick + dR), 1.5 * u);
    dashes(false);
    const double my = V.Y(kPlatenRest + 0.5 * kPlatenThick + dR);
    glBegin(GL_TRIANGLES);
    glVertex2d(V.X(1.34), my);
    glVertex2d(V.X(1.34) + 14 * u, my + 8 * u);
    glVertex2d(V.X(1.34) + 14 * u, my - 8 * u);
    glEnd();
    text(V.X(1.34) + 18 * u, centredTextY(my, fs), "x_ref", fs);
}

namespace {

// Car geometry [display m]: bogie centres at +-kCarBogie, axles +-kCarAxle
// about them, the body +-kCarBody long; heights from the platen up.
constexpr double kCarBogie = 2.4, kCarAxle = 0.6, kCarBody = 3.6;
constexpr double kCarWheel = 0.25, kCarPrimary = 0.40, kCarBogieH = 0.30, kCarSecondary = 0.50,
                 kCarBodyH = 0.80;

/// A body drawn as the quad over [x0, x1] display m, its bottom at rest at
/// `bottom`, raised by e x and tilted by `slope` [display m per display m]
/// about `centre`.
void tiltedBody(const TableView& V, double x0, double x1, double bottom, double height, double e, double x,
                double slope, double centre, const Color& fill, double lw) {
    const auto y = [&](double X) { return bottom + e * x + (X - centre) * slope; };
    const auto corners = [&](GLenum mode) {  // filled, then outlined
        glBegin(mode);
        glVertex2d(V.X(x0), V.Y(y(x0)));
        glVertex2d(V.X(x1), V.Y(y(x1)));
        glVertex2d(V.X(x1), V.Y(y(x1) + height));
        glVertex2d(V.X(x0), V.Y(y(x0) + height));
        glEnd();
    };
    color(fill);
    corners(GL_QUADS);
    color(kInk);
    glLineWidth(float(lw));
    corners(GL_LINE_LOOP);
}

}  // namespace

void SceneDrawer::drawCar(const SceneState& s, const SceneLayout& L) const {
    const PixelRect& P = L.table;
    const double u = L.unit;
    const int fs = L.fontScale;
    const double e = m_style.exaggeration;
    const int tables = m_style.carTables;
    const CarSceneState& car = s.car;
    const double lc = m_style.halfBogieSpacing, lt = m_style.halfWheelbase;

    const double platenTop = kPlatenRest + kPlatenThick;
    const double wheelCentre = platenTop + kRailHeight + kCarWheel;
    const double bogieBottom = wheelCentre + 0.06 + kCarPrimary;
    const double bodyBottom = bogieBottom + kCarBogieH + kCarSecondary;
    const double xMin = -5.2, xMax = 4.2, yMin = -0.05, yMax = bodyBottom + kCarBodyH + 0.45;
    TableView V;
    V.s = std::min(P.w / (xMax - xMin), P.h / (yMax - yMin));
    V.cx = P.x + 0.5 * P.w - 0.5 * (xMax + xMin) * V.s;
    V.y0 = P.y + 0.5 * (P.h - (yMax - yMin) * V.s) - yMin * V.s;
    const double lw = 1.6 * u;

    // Axle i (front to rear) at display X; its table, from the car's numbering of tables.
    const double axleX[4] = {kCarBogie + kCarAxle, kCarBogie - kCarAxle, -kCarBogie + kCarAxle,
                             -kCarBogie - kCarAxle};
    const auto tableOf = [&](int axle) { return tables == 4 ? axle : tables == 2 ? axle / 2 : 0; };
    const auto tableValue = [](const std::vector<double>& v, int j) {
        return size_t(j) < v.size() ? v[size_t(j)] : 0.0;
    };

    // Foundation, rest level and the scale bar, as for the quarter vehicle.
    color(kFoundation);
    fillRect(V.X(-4.0), V.Y(0), V.X(4.0), V.Y(0.2));
    color(kSteelDark);
    for (double x = -3.95; x < 3.8; x += 0.2) line(V.X(x), V.Y(0.02), V.X(x + 0.15), V.Y(0.18), u);
    color(kMuted);
    dashes(true);
    line(V.X(-4.05), V.Y(kPlatenRest), V.X(4.05), V.Y(kPlatenRest), u);
    dashes(false);
    const double bar = niceFloor(0.3 / e);
    const double bx = V.X(-4.05);
    color(kInk);
    line(bx, V.Y(kPlatenRest), bx, V.Y(kPlatenRest + e * bar), lw);
    line(bx - 5 * u, V.Y(kPlatenRest), bx + 5 * u, V.Y(kPlatenRest), lw);
    line(bx - 5 * u, V.Y(kPlatenRest + e * bar), bx + 5 * u, V.Y(kPlatenRest + e * bar), lw);
    const std::string barLabel = lengthLabel(bar);
    text(bx - 8 * u - textWidth(barLabel, fs), centredTextY(V.Y(kPlatenRest + e * bar), fs), barLabel, fs);

    // Each table: actuator, ghost at x_ref_j, platen at x_table_j.
    for (int j = 0; j < tables; ++j) {
        double x0 = 1e9, x1 = -1e9;
        for (int i = 0; i < 4; ++i)
            if (tableOf(i) == j) {
                x0 = std::min(x0, axleX[i] - 0.4);
                x1 = std::max(x1, axleX[i] + 0.4);
            }
        const double c = 0.5 * (x0 + x1);
        const double dT = e * tableValue(car.xTables, j), dR = e * tableValue(car.xRefs, j);
        color(kRod);
        fillRect(V.X(c - 0.05), V.Y(0.6), V.X(c + 0.05), V.Y(kPlatenRest + dT));
        color(kSteel);
        fillRect(V.X(c - 0.2), V.Y(0.2), V.X(c + 0.2), V.Y(0.85));
        color(kSteelDark);
        fillRect(V.X(c - 0.22), V.Y(0.80), V.X(c + 0.22), V.Y(0.87));
        color(kReferenceFill);
        fillRect(V.X(x0), V.Y(kPlatenRest + dR), V.X(x1), V.Y(platenTop + dR));
        color(kPlaten);
        fillRect(V.X(x0), V.Y(kPlatenRest + dT), V.X(x1), V.Y(platenTop + dT));
        color(kReference);
        dashes(true);
        strokeRect(V.X(x0), V.Y(kPlatenRest + dR), V.X(x1), V.Y(platenTop + dR), 1.5 * u);
        dashes(false);
        color(kPanel);
        const std::string label = tables == 4 ? format("%d", j + 1) : format("table %d", j + 1);
        text(V.X(c) - 0.5 * textWidth(label, fs),
             centredTextY(V.Y(kPlatenRest + 0.5 * kPlatenThick + dT), fs), label, fs);
    }

    // Wheel sets on their platens, primary suspensions up to the bogies.
    const double bogieX[2] = {kCarBogie, -kCarBogie};
    // A pitch theta tilts a body by slope(theta, xi per display m) [display m per display m].
    const double p = m_style.pitchExaggeration;
    const auto slope = [&](double theta, double metresPerDisplay) {
        return p > 0 ? p * theta : e * metresPerDisplay * theta;
    };
    const double perDisplayBogie = lt / kCarAxle, perDisplayBody = lc / kCarBogie;  // [m per display m]
    for (int i = 0; i < 4; ++i) {
        const int b = i / 2;
        const double dT = e * tableValue(car.xTables, tableOf(i));
        const double cx = axleX[i], cy = wheelCentre + dT;
        color(kSteelDark);
        fillRect(V.X(cx - 0.22), V.Y(platenTop + dT), V.X(cx + 0.22), V.Y(platenTop + kRailHeight + dT));
        color(kWheelRim);
        fillCircle(V.X(cx), V.Y(cy), kCarWheel * V.s);
        color(kWheel);
        fillCircle(V.X(cx), V.Y(cy), 0.85 * kCarWheel * V.s);
        color(kRod);
        fillCircle(V.X(cx), V.Y(cy), 0.07 * V.s);
        // The bogie's underside above this axle: x_t + xi theta_t at xi = +-l_t.
        const double top =
            bogieBottom + e * car.xBogie[b] + (cx - bogieX[b]) * slope(car.thetaBogie[b], perDisplayBogie);
        const double y0 = cy + 0.06, y1 = std::max(top, y0 + 0.05);
        color(kInk);
        spring(V.X(cx - 0.12), V.Y(y0), V.Y(y1), 0.06 * V.s, lw);
        damper(V.X(cx + 0.12), V.Y(y0), V.Y(y1), 0.05 * V.s, lw, kCarPrimary * V.s);
    }

    // Bogies, the secondary suspensions at their centres, the car body.
    for (int b = 0; b < 2; ++b) {
        const double c = bogieX[b];
        tiltedBody(V, c - kCarAxle - 0.3, c + kCarAxle + 0.3, bogieBottom, kCarBogieH, e, car.xBogie[b],
                   slope(car.thetaBogie[b], perDisplayBogie), c, kMassColors[0], u);
        color(kPanel);
        const std::string label = format("bogie %d", b + 1);
        text(V.X(c) - 0.5 * textWidth(label, fs),
             centredTextY(V.Y(bogieBottom + 0.5 * kCarBogieH + e * car.xBogie[b]), fs), label, fs);
        const double y0 = bogieBottom + kCarBogieH + e * car.xBogie[b];
        const double y1 =
            std::max(bodyBottom + e * car.xBody + c * slope(car.thetaBody, perDisplayBody), y0 + 0.05);
        color(kInk);
        spring(V.X(c - 0.25), V.Y(y0), V.Y(y1), 0.08 * V.s, lw);
        damper(V.X(c + 0.25), V.Y(y0), V.Y(y1), 0.07 * V.s, lw, kCarSecondary * V.s);
    }
    tiltedBody(V, -kCarBody, kCarBody, bodyBottom, kCarBodyH, e, car.xBody,
               slope(car.thetaBody, perDisplayBody), 0, kMassColors[1], u);
    color(kPanel);
    const std::string name = format("car body, pitch %+.2g mrad", 1e3 * car.thetaBody);
    text(V.X(0) - 0.5 * textWidth(name, fs),
         centredTextY(V.Y(bodyBottom + 0.5 * kCarBodyH + e * car.xBody), fs), name, fs);
    color(kMuted);
    text(V.X(kCarBody) - textWidth("front ->", fs), V.Y(bodyBottom + kCarBodyH + 0.12) + 0, "front ->", fs);
}

void SceneDrawer::drawTrace(const SceneState& s, const SceneLayout& L) const {
    const PixelRect& P = L.trace;
    const double u = L.unit;
    const int fs = L.fontScale;
    color(kPanel);
    fillRect(P.x, P.y, P.x + P.w, P.y + P.h);
    color(kGrid);
    line(P.x, P.y + 0.5 * P.h, P.x + P.w, P.y + 0.5 * P.h, u);
    for (int i = 1; i < 4; ++i) line(P.x + P.w * i / 4, P.y, P.x + P.w * i / 4, P.y + P.h, u);
    color(kMuted);
    strokeRect(P.x, P.y, P.x + P.w, P.y + P.h, u);

    const double R = m_style.traceRange > 0 ? m_style.traceRange : 1e-3;
    const double W = m_style.traceWindow > 0 ? m_style.traceWindow : 1.0;
    auto px = [&](double t) { return P.x + P.w * (1.0 - (s.t - t) / W); };
    auto py = [&](double x) { return P.y + 0.5 * P.h + 0.5 * P.h * std::clamp(x / R, -1.0, 1.0); };
    std::vector<std::pair<double, double>> ref, table;
    for (const auto& p : s.trace) {
        ref.push_back({px(p.t), py(p.xRef)});
        table.push_back({px(p.t), py(p.xTable)});
    }
    color(kReference);
    polyline(ref, 1.8 * u);
    color(kTableTrace);
    polyline(table, 1.8 * u);

    const double pad = 6 * u, ch = kCellHeight * fs;
    color(kInk);
    // The car's trace is table 1's (RunRecording: x_ref_1, x_table_1).
    const bool car = m_style.carTables > 0;
    const std::string refName = car ? "x_ref_1" : "x_ref", tableName = car ? "x_table_1" : "x_table";
    text(P.x, P.y + P.h + pad,
         car ? format("table 1 of %d, last %g s", m_style.carTables, W)
             : format("x_ref and x_table, last %g s", W),
         fs);
    color(kMuted);
    text(P.x + pad, P.y + P.h - pad - ch, "+" + lengthLabel(R), fs);
    text(P.x + pad, P.y + pad, "-" + lengthLabel(R), fs);
    text(P.x, P.y - pad - ch, format("t-%g s", W), fs);
    text(P.x + P.w - textWidth("t", fs), P.y - pad - ch, "t", fs);
    // Legend centred under the panel, on the time labels' line.
    const double ly = P.y - pad - ch;
    const double sample = 28 * u, gapW = 6 * u, between = 30 * u;
    const double legendW = 2 * (sample + gapW) + textWidth(refName, fs) + between + textWidth(tableName, fs);
    double lx = P.x + 0.5 * (P.w - legendW);
    color(kReference);
    line(lx, ly + 0.6 * ch, lx + sample, ly + 0.6 * ch, 2 * u);
    text(lx + sample + gapW, ly, refName, fs);
    lx += sample + gapW + textWidth(refName, fs) + between;
    color(kTableTrace);
    line(lx, ly + 0.6 * ch, lx + sample, ly + 0.6 * ch, 2 * u);
    text(lx + sample + gapW, ly, tableName, fs);
}

void SceneDrawer::drawBridge(const SceneState& s, const SceneLayout& L, double factor) const {
    const PixelRect& P = L.bridge;
    const double u = L.unit;
    const int fs = L.fontScale;
    const double ch = kCellHeight * fs;
    color(kSky);
    fillRect(P.x, P.y, P.x + P.w, P.y + P.h);
    color(kGrid);
    strokeRect(P.x, P.y, P.x + P.w, P.y + P.h, u);

    const double x0 = m_style.pathStart, x1 = std::max(m_style.pathEnd, x0 + 1.0);
    const double pad = 20 * u;
    const double sx = (P.w - 2 * pad) / (x1 - x0);  // px per metre along the bridge
    auto X = [&](double x) { return P.x + pad + (x - x0) * sx; };
    const double trackY = P.y + 0.52 * P.h;  // undeformed track [px]
    const double groundY = P.y + 0.13 * P.h;
    const double dy = factor * sx;  // px per metre of deflection
    const double girder = 9 * u;    // girder depth drawn [px]
    const BridgeLayout& B = m_style.bridge;

    // Ground and the rigid track before and after the bridge.
    color(kFoundation);
    fillRect(P.x + u, P.y + u, P.x + P.w - u, groundY);
    color(kSteelDark);
    line(X(x0), trackY, X(0), trackY, 2.5 * u);
    line(X(B.totalLength()), trackY, X(x1), trackY, 2.5 * u);
    // Undeformed line of the spans.
    color(kMuted);
    dashes(true);
    line(X(0), trackY, X(B.totalLength()), trackY, u);
    dashes(false);

    for (size_t i = 0; i < B.spans.size(); ++i) {
        const double a = B.spanStart(i), len = B.spans[i];
        const double w = i < s.midspans.size() ? s.midspans[i] : 0.0;
        // Piers (abutments at the ends) under the supports.
        color(kSteel);
        for (double xs : {a, a + len}) fillRect(X(xs) - 4 * u, groundY, X(xs) + 4 * u, trackY - girder);
        // Girder: half sine scaled by the midspan deflection (downward positive).
        color(kGirder);
        glBegin(GL_QUAD_STRIP);
        const int n = 64;
        for (int k = 0; k <= n; ++k) {
            const double xi = double(k) / n;
            const double y = trackY - w * std::sin(kPi * xi) * dy;
            glVertex2d(X(a + xi * len), y);
            glVertex2d(X(a + xi * len), y - girder);
        }
        glEnd();
        color(kInk);
        const std::string label = format("span %zu", i + 1);
        text(X(a + 0.5 * len) - 0.5 * textWidth(label, fs), groundY + 4 * u, label, fs);
    }

    // The wheel's path (track under the wheel, as sent to the table) so far.
    std::vector<std::pair<double, double>> path;
    for (const auto& p : s.wheelPath) path.push_back({X(p.x), trackY + p.y * dy});
    color(kReference);
    polyline(path, 1.5 * u);

    // Wheel(s), the vehicle's sketch, the track deformation under each
    // wheel and F_I: the quarter vehicle's one wheel at x_vehicle, or the
    // car's four, axle 1 (the front) at x_vehicle and the others behind it
    // at their true offsets 2 l_t, 2 l_c, 2 (l_c + l_t).
    const bool car = !s.axleYRefs.empty();
    // The car's wheels no wider than apart: a bogie's two axles 2 l_t apart stay two.
    const double r = car ? std::max(1.5 * u, std::min(7 * u, 0.4 * 2 * m_style.halfWheelbase * sx)) : 7 * u;
    std::vector<double> axleX{s.xVehicle}, axleY{s.yRef};
    if (car) {
        const double lc = m_style.halfBogieSpacing, lt = m_style.halfWheelbase;
        const double offsets[4] = {0, 2 * lt, 2 * lc, 2 * (lc + lt)};
        axleX.clear();
        axleY = s.axleYRefs;
        for (size_t i = 0; i < s.axleYRefs.size(); ++i)
            axleX.push_back(s.xVehicle - offsets[std::min<size_t>(i, 3)]);
    }
    double left = HUGE_VAL, right = -HUGE_VAL, top = -HUGE_VAL;
    for (size_t i = 0; i < axleX.size(); ++i) {
        const double wx = X(axleX[i]), wy = trackY + axleY[i] * dy;
        color(kReference);
        line(wx, trackY, wx, wy, 2 * u);
        color(kWheel);
        fillCircle(wx, wy + r, r);
        left = std::min(left, wx);
        right = std::max(right, wx);
        top = std::max(top, wy + 2 * r);
    }
    if (car) {
        // A bogie over each pair of axles, the car body over both.
        color(kMassColors[0]);
        for (size_t b = 0; b + 1 < axleX.size(); b += 2)
            fillRect(X(axleX[b + 1]) - 4 * u, top + 4 * u, X(axleX[b]) + 4 * u, top + 10 * u);
        color(kMassColors[1]);
        fillRect(left - 6 * u, top + 14 * u, right + 6 * u, top + 28 * u);
        left -= 6 * u;
        right += 6 * u;
    } else {
        color(kMassColors[0]);
        fillRect(left - 14 * u, top + 6 * u, left + 14 * u, top + 14 * u);
        color(kMassColors[1]);
        fillRect(left - 26 * u, top + 20 * u, left + 26 * u, top + 38 * u);
        left -= 26 * u;
        right += 26 * u;
    }
    // The wheel's numbers on two lines under the panel's title, beside the
    // sketch (right of it, else left): never under it. Two short lines fit
    // on one side or the other of any sketch at every frame size.
    color(kInk);
    const std::string info1 = format(car ? "x = %.1f m   F_I_1 = %.1f kN" : "x = %.1f m   F_I = %.1f kN",
                                     s.xVehicle, s.contactForce * 1e-3),
                      info2 = format(car ? "y_axle_1 = %+.3f mm" : "y_ref = %+.3f mm", s.yRef * 1e3);
    const double infoW = std::max(textWidth(info1, fs), textWidth(info2, fs));
    double tx = right + pad;
    if (tx + infoW > P.x + P.w - pad) tx = left - pad - infoW;
    tx = std::max(tx, P.x + pad);
    text(tx, P.y + P.h - pad - 2.5 * ch, info1, fs);
    text(tx, P.y + P.h - pad - 3.7 * ch, info2, fs);

    std::string spans;
    for (size_t i = 0; i < B.spans.size(); ++i) spans += format(i ? " + %g" : "%g", B.spans[i]);
    color(kMuted);
    text(P.x + pad, P.y + P.h - pad - ch,
         format("bridge: %s m spans, gap %g m; %s (red)", spans.c_str(), B.gap,
                car ? "axle 1's path y_axle_1" : "wheel path y_ref"),
         fs);
}

}  // namespace vrths
