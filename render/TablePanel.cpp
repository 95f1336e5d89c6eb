// The table panel of SceneDrawer: the tables and the specimen on them,
// drawn from the specimen's sketch (SpecimenSketch.h).
#include <GL/gl.h>

#include <algorithm>
#include <cmath>

#include "BitmapFont.h"
#include "SceneDrawer.h"
#include "ScenePrimitives.h"

namespace vrths {

using namespace scene;

namespace {

/// Display-metre to pixel map of the table panel.
struct TableView {
    double cx = 0, y0 = 0, s = 1;  // centre x [px], y of display 0 [px], px per display metre
    double X(double x) const { return cx + x * s; }
    double Y(double y) const { return y0 + y * s; }
};

/// One frame's table panel: the view, the sketch and the state's values.
struct TablePainter {
    TableView V;
    const SpecimenSketch& k;
    const SpecimenDescription& d;
    const SceneState& s;
    double e = 1, pitch = 0, u = 1, lw = 1;
    int fs = 1;

    static double valueOf(const std::vector<double>& v, size_t i, double fallback) {
        return i < v.size() ? v[i] : fallback;
    }
    /// Table j's displacement and reference, drawn [display m].
    double table(int j) const { return e * valueOf(s.xTables, size_t(j), j == 0 ? s.xTable : 0.0); }
    double reference(int j) const { return e * valueOf(s.xRefs, size_t(j), j == 0 ? s.xRef : 0.0); }
    double bounce(int b) const { return valueOf(s.coordinates, size_t(d.bounceIndex(b)), 0.0); }
    double theta(int b) const {
        const int i = d.pitchIndex(b);
        return i < 0 ? 0.0 : valueOf(s.coordinates, size_t(i), 0.0);
    }
    /// Body b's tilt [display m per display m]: a point at display dx from
    /// its centre stands at xi = dx / scale [m] and moves by xi theta.
    double slope(int b) const {
        const double scale = k.bodies[size_t(b)].scale;
        if (scale <= 0) return 0.0;
        return pitch > 0 ? pitch * theta(b) : e * theta(b) / scale;
    }
    /// Body b's underside at display x [display m].
    double underside(int b, double x) const {
        const SketchBody& kb = k.bodies[size_t(b)];
        return kb.bottom + e * bounce(b) + (x - kb.x) * slope(b);
    }
    double wheelCentre(int w) const { return k.wheelCentre + table(k.wheelsets[size_t(w)].table); }
    /// Where an element's lower point is, at display x [display m].
    double lowerY(const SpecimenPoint& p, double x) const {
        if (p.onWheelset()) return wheelCentre(p.wheelset) + kAxleBox;
        return underside(p.body, x) + k.bodies[size_t(p.body)].height;
    }

    void foundationAndScale() const;
    void actuatorAndPlaten(int j) const;
    void wheelset(int w) const;
    void element(const SpecimenElement& el) const;
    void body(int b) const;
    void ghostOutlines() const;
};

void TablePainter::foundationAndScale() const {
    const double f = k.foundationHalf;
    color(kFoundation);
    fillRect(V.X(-f), V.Y(0), V.X(f), V.Y(0.2));
    color(kSteelDark);
    for (double x = -f + 0.05; x < f - 0.2; x += 0.2) line(V.X(x), V.Y(0.02), V.X(x + 0.15), V.Y(0.18), u);
    // Rest level of the platens and the scale bar from it up by `bar` of true displacement.
    color(kMuted);
    dashes(true);
    line(V.X(-f - 0.05), V.Y(kPlatenRest), V.X(f + 0.05), V.Y(kPlatenRest), u);
    dashes(false);
    const double bar = niceFloor(0.3 / e);  // [m]
    const double bx = V.X(-f - 0.05), y0 = V.Y(kPlatenRest), y1 = V.Y(kPlatenRest + e * bar);
    color(kInk);
    line(bx, y0, bx, y1, lw);
    line(bx - 5 * u, y0, bx + 5 * u, y0, lw);
    line(bx - 5 * u, y1, bx + 5 * u, y1, lw);
    if (!k.alongVehicle)  // beside the chain's taller bar; the car's would run into its label
        text(bx - 8 * u - textWidth("0", fs), centredTextY(y0, fs), "0", fs);
    const std::string barLabel = lengthLabel(bar);
    text(bx - 8 * u - textWidth(barLabel, fs), centredTextY(y1, fs), barLabel, fs);
}

void TablePainter::actuatorAndPlaten(int j) const {
    const SketchTable& t = k.tables[size_t(j)];
    const double c = t.centre(), a = k.actuatorScale, dT = table(j), dR = reference(j);
    // Piston rod (moves with the platen), then the fixed cylinder.
    color(kRod);
    fillRect(V.X(c - 0.07 * a), V.Y(0.6), V.X(c + 0.07 * a), V.Y(kPlatenRest + dT));
    color(kSteel);
    fillRect(V.X(c - 0.28 * a), V.Y(0.2), V.X(c + 0.28 * a), V.Y(0.85));
    color(kSteelDark);
    fillRect(V.X(c - 0.30 * a), V.Y(0.80), V.X(c + 0.30 * a), V.Y(0.87));
    fillRect(V.X(c - 0.30 * a), V.Y(0.20), V.X(c + 0.30 * a), V.Y(0.26));
    if (!k.alongVehicle) text(V.X(c + 0.36), centredTextY(V.Y(0.52), fs), "actuator", fs);
    // Ghost of the platen at the reference position, then the platen.
    color(kReferenceFill);
    fillRect(V.X(t.x0), V.Y(kPlatenRest + dR), V.X(t.x1), V.Y(kPlatenRest + kPlatenThick + dR));
    color(kPlaten);
    fillRect(V.X(t.x0), V.Y(kPlatenRest + dT), V.X(t.x1), V.Y(kPlatenRest + kPlatenThick + dT));
    if (t.label.empty()) return;
    color(kPanel);
    const double y = centredTextY(V.Y(kPlatenRest + 0.5 * kPlatenThick + dT), fs);
    if (k.alongVehicle)
        text(V.X(c) - 0.5 * textWidth(t.label, fs), y, t.label, fs);
    else
        text(V.X(t.x0 + 0.1), y, t.label, fs);
}

void TablePainter::wheelset(int w) const {
    const double cx = k.wheelsets[size_t(w)].x, r = k.wheelRadius;
    const double base = kPlatenRest + kPlatenThick + table(k.wheelsets[size_t(w)].table), cy = wheelCentre(w);
    const double rail = k.alongVehicle ? 0.22 : 0.35;
    color(kSteelDark);
    fillRect(V.X(cx - rail), V.Y(base), V.X(cx + rail), V.Y(base + kRailHeight));
    color(kWheelRim);
    fillCircle(V.X(cx), V.Y(cy), r * V.s);
    color(kWheel);
    fillCircle(V.X(cx), V.Y(cy), 0.85 * r * V.s);
    if (!k.alongVehicle) {  // the axle and its axle boxes, room for their name
        color(kSteelDark);
        fillRect(V.X(cx - 0.62), V.Y(cy - kAxleBox), V.X(cx + 0.62), V.Y(cy + kAxleBox));
    }
    color(kRod);
    fillCircle(V.X(cx), V.Y(cy), (k.alongVehicle ? 0.07 : 0.09) * V.s);
    if (!k.alongVehicle) {
        color(kInk);
        text(V.X(cx + 0.72), centredTextY(V.Y(cy), fs), "wheel set", fs);
    }
}

/// A spring (left) and a dashpot (right) from the lower point up to the upper.
void TablePainter::element(const SpecimenElement& el) const {
    const SketchBody& upper = k.bodies[size_t(el.upper.body)];
    const double x = k.pointX(el.upper);
    double half, coil;
    if (k.alongVehicle) {
        half = el.lower.onWheelset() ? 0.12 : 0.25;
        coil = el.lower.onWheelset() ? 0.06 : 0.08;
    } else {  // as wide as the narrower of the bodies it joins allows
        const double lowerHalf =
            el.lower.onWheelset() ? 0.5 : k.bodies[size_t(el.lower.body)].halfLength - 0.3;
        half = std::min(lowerHalf, upper.halfLength - 0.25);
        coil = 0.09;
    }
    const double y0 = lowerY(el.lower, x), y1 = std::max(underside(el.upper.body, x), y0 + 0.05);
    color(kInk);
    spring(V.X(x - half), V.Y(y0), V.Y(y1), coil * V.s, lw);
    damper(V.X(x + half), V.Y(y0), V.Y(y1), (coil - 0.01) * V.s, lw, upper.suspension * V.s);
}

/// Body b as a quad raised by e x and tilted by its slope about its centre.
void TablePainter::body(int b) const {
    const SketchBody& kb = k.bodies[size_t(b)];
    const double x0 = kb.x - kb.halfLength, x1 = kb.x + kb.halfLength;
    const auto corners = [&](GLenum mode) {  // filled, then outlined
        glBegin(mode);
        glVertex2d(V.X(x0), V.Y(underside(b, x0)));
        glVertex2d(V.X(x1), V.Y(underside(b, x1)));
        glVertex2d(V.X(x1), V.Y(underside(b, x1) + kb.height));
        glVertex2d(V.X(x0), V.Y(underside(b, x0) + kb.height));
        glEnd();
    };
    color(kMassColors[size_t(kb.level - 1) % 4]);
    corners(GL_QUADS);
    color(kInk);
    glLineWidth(float(u));
    corners(GL_LINE_LOOP);
    std::string label = kb.label;
    if (kb.top && d.pitchIndex(b) >= 0) label += format(", pitch %+.2g mrad", 1e3 * theta(b));
    const double yc = kb.bottom + e * bounce(b) + 0.5 * kb.height;
    color(kPanel);
    text(V.X(kb.x) - 0.5 * textWidth(label, fs), centredTextY(V.Y(yc), fs), label, fs);
    if (kb.top && k.alongVehicle) {
        color(kMuted);
        text(V.X(x1) - textWidth("front ->", fs), V.Y(kb.bottom + kb.height + 0.12), "front ->", fs);
    }
}

/// Each platen's ghost outline on top of everything; with room, a marker.
void TablePainter::ghostOutlines() const {
    color(kReference);
    for (size_t j = 0; j < k.tables.size(); ++j) {
        const SketchTable& t = k.tables[j];
        const double dR = reference(int(j));
        dashes(true);
        strokeRect(V.X(t.x0), V.Y(kPlatenRest + dR), V.X(t.x1), V.Y(kPlatenRest + kPlatenThick + dR),
                   1.5 * u);
        dashes(false);
        if (k.alongVehicle) continue;
        const double mx = V.X(t.x1 + 0.04), my = V.Y(kPlatenRest + 0.5 * kPlatenThick + dR);
        fillTriangle(mx, my, mx + 14 * u, my + 8 * u, mx + 14 * u, my - 8 * u);
        text(mx + 18 * u, centredTextY(my, fs), "x_ref", fs);
    }
}

}  // namespace

void SceneDrawer::drawTable(const SceneState& s, const SceneLayout& L) const {
    const PixelRect& P = L.table;
    const SpecimenSketch& k = m_sketch;
    TablePainter p{TableView{}, k, m_style.specimen, s};
    p.e = m_style.exaggeration;
    p.pitch = m_style.pitchExaggeration;
    p.u = L.unit;
    p.lw = 1.6 * L.unit;
    p.fs = L.fontScale;
    const double yMin = -0.05;
    p.V.s = std::min(P.w / (k.xMax - k.xMin), P.h / (k.yMax - yMin));
    p.V.cx = P.x + 0.5 * P.w - 0.5 * (k.xMax + k.xMin) * p.V.s;
    p.V.y0 = P.y + 0.5 * (P.h - (k.yMax - yMin) * p.V.s) - yMin * p.V.s;

    p.foundationAndScale();
    for (int j = 0; j < int(k.tables.size()); ++j) p.actuatorAndPlaten(j);
    for (int w = 0; w < int(k.wheelsets.size()); ++w) p.wheelset(w);
    // Level by level from the wheel sets up: the elements under a body, then the body.
    for (int level = 1; level <= k.maxLevel(); ++level) {
        for (const SpecimenElement& el : m_style.specimen.elements)
            if (el.upper.body >= 0 && k.bodies[size_t(el.upper.body)].level == level) p.element(el);
        for (int b = 0; b < int(k.bodies.size()); ++b)
            if (k.bodies[size_t(b)].level == level) p.body(b);
    }
    p.ghostOutlines();
}

}  // namespace vrths
