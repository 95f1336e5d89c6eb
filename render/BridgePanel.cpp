// The bridge panel of SceneDrawer: the spans' deflected shapes, the piers,
// the wheel's path, and the specimen's wheels and bodies riding over them.
#include <GL/gl.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "BitmapFont.h"
#include "SceneDrawer.h"
#include "ScenePrimitives.h"

namespace vrths {

using namespace scene;

namespace {

/// Metres along the bridge and of deflection to panel pixels.
struct BridgeView {
    double x0 = 0, sx = 1;      // pixel of x = 0, px per metre along the bridge
    double trackY = 0, dy = 1;  // undeformed track [px], px per metre of deflection
    double X(double x) const { return x0 + x * sx; }
};

/// A wheel at each wheel set, axle 1 (the front) at x_vehicle and the others
/// at their offsets behind it, the track's deformation under each, a sketch
/// of the bodies over their wheels (level by level), and axle 1's numbers.
void drawVehicleOnBridge(const SceneState& s, const BridgeView& v, const SceneLayout& L,
                         const SpecimenDescription& d, const SpecimenSketch& k) {
    const PixelRect& P = L.bridge;
    const double u = L.unit, pad = 20 * u, ch = kCellHeight * L.fontScale;
    const int fs = L.fontScale;
    const bool numbered = !s.axleYRefs.empty();
    std::vector<double> offsets;
    for (const SpecimenWheelset& w : d.wheelsets) offsets.push_back(w.offset);
    if (offsets.empty()) offsets.push_back(0.0);
    // Wheels no wider than apart: a bogie's two axles 2 l_t apart stay two.
    double gap = HUGE_VAL;
    for (size_t i = 0; i < offsets.size(); ++i)
        for (size_t j = 0; j < i; ++j)
            if (offsets[i] != offsets[j]) gap = std::min(gap, std::abs(offsets[i] - offsets[j]));
    const double r = gap < HUGE_VAL ? std::max(1.5 * u, std::min(7 * u, 0.4 * gap * v.sx)) : 7 * u;
    std::vector<double> wheelX;
    double left = HUGE_VAL, right = -HUGE_VAL, top = -HUGE_VAL;
    for (size_t i = 0; i < offsets.size(); ++i) {
        const double y = numbered ? (i < s.axleYRefs.size() ? s.axleYRefs[i] : 0.0) : s.yRef;
        const double wx = v.X(s.xVehicle - offsets[i]), wy = v.trackY + y * v.dy;
        color(kReference);
        line(wx, v.trackY, wx, wy, 2 * u);
        color(kWheel);
        fillCircle(wx, wy + r, r);
        wheelX.push_back(wx);
        left = std::min(left, wx);
        right = std::max(right, wx);
        top = std::max(top, wy + 2 * r);
    }
    // Each level of bodies over the wheels it stands on: the chain's as
    // blocks over its one wheel, the car's bogies over their pairs, its body over all.
    const bool along = k.alongVehicle;
    double base = top, widest = 0;
    for (int level = 1; level <= k.maxLevel(); ++level) {
        const double h = (along ? 6 + 8 * (level - 1) : 8 + 10 * (level - 1)) * u;
        const double side = (along ? 4 + 2 * (level - 1) : 14 + 12 * (level - 1)) * u;
        const double y0 = base + (along ? 4 : 6) * u;
        for (size_t b = 0; b < k.bodies.size(); ++b) {
            if (k.bodies[b].level != level || k.wheelsetsUnder[b].empty()) continue;
            double l = HUGE_VAL, rr = -HUGE_VAL;
            for (int w : k.wheelsetsUnder[b]) {
                l = std::min(l, wheelX[size_t(w)]);
                rr = std::max(rr, wheelX[size_t(w)]);
            }
            color(kMassColors[size_t(level - 1) % 4]);
            fillRect(l - side, y0, rr + side, y0 + h);
        }
        base = y0 + h;
        widest = side;
    }
    left -= widest;
    right += widest;
    // The wheel's numbers on two lines under the panel's title, beside the
    // sketch (right of it, else left): never under it. Two short lines fit
    // on one side or the other of any sketch at every frame size.
    color(kInk);
    const std::string info1 = format(numbered ? "x = %.1f m   F_I_1 = %.1f kN" : "x = %.1f m   F_I = %.1f kN",
                                     s.xVehicle, s.contactForce * 1e-3),
                      info2 = format(numbered ? "y_axle_1 = %+.3f mm" : "y_ref = %+.3f mm", s.yRef * 1e3);
    const double infoW = std::max(textWidth(info1, fs), textWidth(info2, fs));
    double tx = right + pad;
    if (tx + infoW > P.x + P.w - pad) tx = left - pad - infoW;
    tx = std::max(tx, P.x + pad);
    text(tx, P.y + P.h - pad - 2.5 * ch, info1, fs);
    text(tx, P.y + P.h - pad - 3.7 * ch, info2, fs);
}

}  // namespace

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
    const BridgeView view{P.x + pad - x0 * sx, sx, P.y + 0.52 * P.h, factor * sx};
    const auto X = [&](double x) { return view.X(x); };
    const double trackY = view.trackY;  // undeformed track [px]
    const double groundY = P.y + 0.13 * P.h;
    const double dy = view.dy;    // px per metre of deflection
    const double girder = 9 * u;  // girder depth drawn [px]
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

    drawVehicleOnBridge(s, view, L, m_style.specimen, m_sketch);

    std::string spans;
    for (size_t i = 0; i < B.spans.size(); ++i) spans += format(i ? " + %g" : "%g", B.spans[i]);
    color(kMuted);
    text(P.x + pad, P.y + P.h - pad - ch,
         format("bridge: %s m spans, gap %g m; %s (red)", spans.c_str(), B.gap,
                !s.axleYRefs.empty() ? "axle 1's path y_axle_1" : "wheel path y_ref"),
         fs);
}

}  // namespace vrths
