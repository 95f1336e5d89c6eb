#include "SpecimenSketch.h"

#include <algorithm>
#include <cmath>

namespace vrths {

namespace {

/// Largest |xi| of an element's point on body b [m].
double bodySpan(const SpecimenDescription& d, int b) {
    double span = 0;
    for (const SpecimenElement& e : d.elements)
        for (const SpecimenPoint* p : {&e.upper, &e.lower})
            if (p->body == b) span = std::max(span, std::abs(p->xi));
    return span;
}

/// Display half span of a body's farthest point along the vehicle at `level`.
double levelSpan(int level) { return 0.6 * std::pow(4.0, std::max(0, level - 1)); }

/// Sizes and rest heights of the bodies, level by level from the wheel sets up.
void stackBodies(const SpecimenDescription& d, SpecimenSketch& s) {
    const int levels = s.maxLevel();
    const double platenTop = kPlatenRest + kPlatenThick;
    double below = d.wheelsets.empty() ? platenTop : s.wheelCentre + kAxleBox;
    for (int level = 1; level <= levels; ++level) {
        double top = below;
        for (size_t b = 0; b < s.bodies.size(); ++b) {
            SketchBody& k = s.bodies[b];
            if (k.level != level) continue;
            k.top = level == levels;
            if (s.alongVehicle) {
                k.suspension = level == 1 ? 0.40 : 0.50;
                k.halfLength = 1.5 * levelSpan(level);
                k.height = k.top ? 0.80 : 0.30;
            } else {
                k.suspension = 0.55;
                const bool alone = s.bodies.size() == 1;
                k.halfLength = alone ? 1.2 : k.top ? 1.5 : 0.9;
                k.height = alone ? 0.6 : k.top ? 0.8 : 0.35;
            }
            k.bottom = below + k.suspension;
            top = std::max(top, k.bottom + k.height);
        }
        below = top;
    }
    s.yMax = below + 0.45;
}

/// Display x of each body and wheel set: a body's centre below the point of
/// the element it hangs from, from the top down.
void placeAlong(const SpecimenDescription& d, SpecimenSketch& s) {
    std::vector<int> order(s.bodies.size());
    for (size_t b = 0; b < order.size(); ++b) order[b] = int(b);
    std::stable_sort(order.begin(), order.end(),
                     [&](int a, int b) { return s.bodies[size_t(a)].level > s.bodies[size_t(b)].level; });
    for (int b : order)
        for (const SpecimenElement& e : d.elements)
            if (e.lower.body == b && e.upper.body >= 0)
                s.bodies[size_t(b)].x = s.pointX(e.upper) - s.bodies[size_t(b)].scale * e.lower.xi;
    for (const SpecimenElement& e : d.elements)
        if (e.lower.onWheelset() && e.upper.body >= 0)
            s.wheelsets[size_t(e.lower.wheelset)].x = s.pointX(e.upper);
}

void collectWheelsets(const SpecimenDescription& d, SpecimenSketch& s) {
    s.wheelsetsUnder.assign(s.bodies.size(), {});
    // Levels rise upward: a body's wheel sets are its own and those of the bodies it stands on.
    for (int level = 1; level <= s.maxLevel(); ++level)
        for (const SpecimenElement& e : d.elements) {
            if (e.upper.body < 0 || s.bodies[size_t(e.upper.body)].level != level) continue;
            auto& under = s.wheelsetsUnder[size_t(e.upper.body)];
            if (e.lower.onWheelset())
                under.push_back(e.lower.wheelset);
            else
                for (int w : s.wheelsetsUnder[size_t(e.lower.body)]) under.push_back(w);
            std::sort(under.begin(), under.end());
            under.erase(std::unique(under.begin(), under.end()), under.end());
        }
}

void placeTables(const SpecimenDescription& d, SpecimenSketch& s) {
    for (int j = 0; j < std::max(1, d.tables); ++j) {
        SketchTable t{-1.3, 1.3, ""};
        const std::vector<int> on = d.wheelsetsOnTable(j);
        if (s.alongVehicle && !on.empty()) {
            t.x0 = 1e9, t.x1 = -1e9;
            for (int w : on) {
                t.x0 = std::min(t.x0, s.wheelsets[size_t(w)].x - 0.4);
                t.x1 = std::max(t.x1, s.wheelsets[size_t(w)].x + 0.4);
            }
            t.label = t.x1 - t.x0 < 1.5 ? std::to_string(j + 1) : "table " + std::to_string(j + 1);
        } else if (d.wheelsets.empty()) {
            t.label = "platen";
        }
        s.tables.push_back(t);
    }
}

}  // namespace

int SpecimenSketch::maxLevel() const {
    int m = 0;
    for (const SketchBody& b : bodies) m = std::max(m, b.level);
    return m;
}

double SpecimenSketch::pointX(const SpecimenPoint& p) const {
    if (p.onWheelset()) return wheelsets[size_t(p.wheelset)].x;
    const SketchBody& b = bodies[size_t(p.body)];
    return b.x + b.scale * p.xi;
}

SpecimenSketch sketchSpecimen(const SpecimenDescription& d) {
    SpecimenSketch s;
    for (int b = 0; b < d.numBodies(); ++b) {
        SketchBody k;
        k.level = std::max(1, d.bodies[size_t(b)].level);
        k.label = d.bodies[size_t(b)].name;
        std::replace(k.label.begin(), k.label.end(), '_', ' ');
        const double span = bodySpan(d, b);
        k.scale = span > 0 ? levelSpan(k.level) / span : 0.0;
        s.alongVehicle = s.alongVehicle || span > 0;
        s.bodies.push_back(k);
    }
    s.wheelsets.resize(d.wheelsets.size());
    for (size_t w = 0; w < d.wheelsets.size(); ++w) s.wheelsets[w].table = d.wheelsets[w].table;
    s.wheelRadius = s.alongVehicle ? 0.25 : 0.32;
    s.actuatorScale = s.alongVehicle ? 5.0 / 7.0 : 1.0;
    s.wheelCentre = kPlatenRest + kPlatenThick + kRailHeight + s.wheelRadius;
    placeAlong(d, s);
    stackBodies(d, s);
    collectWheelsets(d, s);
    placeTables(d, s);
    if (s.alongVehicle) {
        double w = 0;
        for (const SketchBody& b : s.bodies) w = std::max(w, std::abs(b.x) + b.halfLength);
        s.xMin = -(w + 1.6);
        s.xMax = w + 0.6;
        s.foundationHalf = w + 0.4;
    } else {
        s.xMin = -2.6;
        s.xMax = 2.3;
        s.foundationHalf = 1.7;
    }
    return s;
}

}  // namespace vrths
