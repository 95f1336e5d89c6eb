#pragma once
// SpecimenDynamics: the equations of motion of any specimen of
// models/Specimen.h on wheel sets whose motion is given, formed element by
// element from the description (not through specimenMatrices: those stay a
// code of their own that the tests compare this against). The Eigen models
// of the specimen (ReferenceModel: on its tables' platens; the ideal tables
// of standard-sampled) take their accelerations here.
//
// A point of a body at xi moves by z + xi theta (linear in the pitch), a
// wheel set's point by z_w. Each element's deflection D = (lower point) -
// (upper point), its force F = k D + c D' pushes the upper point by +F and
// the lower one by -F; on a body a force F at xi gives the bounce F and the
// pitch moment xi F:
//   m_b z_b''      = sum of the forces on body b
//   J_b theta_b''  = sum of xi F over body b's points
// Units SI: m, rad, kg, kg*m^2, N, N*m. The coordinates q are the
// description's (each body's bounce, then its pitch if it pitches).

#include <vector>

#include "Specimen.h"

namespace vrths {

class SpecimenDynamics {
public:
    explicit SpecimenDynamics(const SpecimenDescription& d);

    int numCoordinates() const { return m_n; }
    int numWheelsets() const { return m_w; }

    /// q'' [m/s^2, rad/s^2] at q, q' with the wheel sets at zw [m], vw [m/s]
    /// (numWheelsets() each); when Fw is not null, Fw[i] = the sum of the
    /// forces F of the elements whose lower point is wheel set i (upward on
    /// the body above; the wheel set feels -Fw[i]) [N]. Allocates nothing.
    void accelerations(const double* q, const double* qd, const double* zw, const double* vw, double* qdd,
                       double* Fw) const {
        for (int i = 0; i < m_n; ++i) qdd[i] = 0;
        if (Fw)
            for (int i = 0; i < m_w; ++i) Fw[i] = 0;
        for (const Element& e : m_elements) {
            const double D = displacement(e.lower, q, zw) - displacement(e.upper, q, zw);
            const double Dd = displacement(e.lower, qd, vw) - displacement(e.upper, qd, vw);
            const double F = e.k * D + e.c * Dd;
            push(e.upper, F, qdd, Fw);
            push(e.lower, -F, qdd, Fw);
        }
        for (int i = 0; i < m_n; ++i) qdd[i] /= m_inertia[size_t(i)];
    }

private:
    /// A point: wheel set `wheelset`, or coordinate `bounce` (+ xi times
    /// coordinate `pitch` when pitch >= 0).
    struct Point {
        int wheelset = -1, bounce = -1, pitch = -1;
        double xi = 0;  // [m]
    };
    struct Element {
        Point upper, lower;
        double k = 0, c = 0;  // [N/m], [N*s/m]
    };

    /// The point's displacement (or rate) with the coordinates q and wheel
    /// sets z (or their rates).
    static double displacement(const Point& p, const double* q, const double* z) {
        if (p.wheelset >= 0) return z[p.wheelset];
        return p.pitch >= 0 ? q[p.bounce] + p.xi * q[p.pitch] : q[p.bounce];
    }
    /// Adds a force F on the point (the generalized forces, or a wheel set's
    /// -F to Fw: Fw holds the elements' F at it).
    static void push(const Point& p, double F, double* Q, double* Fw) {
        if (p.wheelset >= 0) {
            if (Fw) Fw[p.wheelset] -= F;
            return;
        }
        Q[p.bounce] += F;
        if (p.pitch >= 0) Q[p.pitch] += p.xi * F;
    }

    int m_n = 0, m_w = 0;
    std::vector<Element> m_elements;
    std::vector<double> m_inertia;  // the mass or pitch inertia of each coordinate [kg, kg*m^2]
};

}  // namespace vrths
