#pragma once
// SpecimenSketch: where the table panel draws a specimen, from its
// description alone (side view, display metres, not to scale; the drawing
// is SceneDrawer's). Two proportions, chosen by the description:
//   a chain: every element acts at its bodies' centres (the quarter
//     vehicle): the bodies stacked over one wheel set on one wide platen;
//   along the vehicle: some element acts off a body's centre (the car):
//     the wheel sets side by side under their bodies, each table's platen
//     under its own wheel sets.
// Along the vehicle, a point at xi (forward) from a body's centre is drawn
// at scale * xi from it, the scale such that the body's farthest point is
// 0.6 x 4^(level - 1) display m out (a bogie's axles 0.6, the car body's
// bogies 2.4): lengths are not to scale, and a body's pitch shows at the
// displacements' factor when its tilt is drawn as exaggeration theta / scale.
// Heights [display m]: the foundation at 0, the platens' bottoms at rest at
// kPlatenRest, each level of bodies on its suspensions above the last.

#include <string>
#include <vector>

#include "models/Specimen.h"

namespace vrths {

constexpr double kPlatenRest = 1.10;  ///< platen bottom at rest [display m]
constexpr double kPlatenThick = 0.20;
constexpr double kRailHeight = 0.06;
constexpr double kAxleBox = 0.06;  ///< axle box above the wheel's centre

struct SketchBody {
    double x = 0;           ///< centre [display m]
    double halfLength = 0;  ///< [display m]
    double bottom = 0;      ///< underside at rest [display m]
    double height = 0;      ///< [display m]
    double scale = 0;       ///< display m per m along the body (0: every point at its centre)
    double suspension = 0;  ///< rest length of the elements under it [display m]
    int level = 1;
    bool top = false;   ///< nothing above it
    std::string label;  ///< its name, '_' as ' '
};

struct SketchWheelset {
    double x = 0;  ///< [display m]
    int table = 0;
};

struct SketchTable {
    double x0 = 0, x1 = 0;  ///< the platen's ends [display m]
    std::string label;      ///< drawn on the platen ("" for none)
    double centre() const { return 0.5 * (x0 + x1); }
};

struct SpecimenSketch {
    bool alongVehicle = false;
    double wheelRadius = 0.32;
    double wheelCentre = 0;          ///< at rest [display m]
    double actuatorScale = 1;        ///< the actuators' widths, relative to the chain's
    std::vector<SketchBody> bodies;  ///< as the description's
    std::vector<SketchWheelset> wheelsets;
    std::vector<SketchTable> tables;
    /// The wheel sets under each body (through the elements below it).
    std::vector<std::vector<int>> wheelsetsUnder;
    double xMin = 0, xMax = 0, yMax = 0;  ///< the panel's extent [display m]
    double foundationHalf = 0;            ///< the foundation's half width [display m]

    int maxLevel() const;
    /// Display x of an element's point on body b at xi [m] (b < 0: wheel set w).
    double pointX(const SpecimenPoint& p) const;
};

SpecimenSketch sketchSpecimen(const SpecimenDescription& d);

}  // namespace vrths
