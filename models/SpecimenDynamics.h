#pragma once
// SpecimenDynamics: the equations of motion of any specimen of
// models/Specimen.h on wheel sets whose motion is given, formed element by
// element from the description (not through specimenMatrices: those stay a
// code of their own that the tests compare this against). The Eigen models
// of the specimen (ReferenceModel: on its tables' platens; the ideal tables
// of standard-sampled) take their accelerations here.
//
// Each element's force F = k D + c D' (SpecimenElement) pushes its points;
// on a body a force F at xi gives the bounce F and the pitch moment xi F:
//   m_b z_b''      = sum of the forces on body b
//   J_b theta_b''  = sum of xi F over body b's points
// Units SI: m, rad, kg, kg*m^2, N, N*m. The coordinates q are the
// description's (each body's bounce, then its pitch if it pitches).
//
// Layout of the state s the caller keeps (n coordinates): q at s[0..n), q'
// at s[n..2n), wheel set w's displacement at s[at(w)] and its rate at
// s[at(w) + 1], `at` given at construction (several wheel sets may share a
// slot: those on one table's platen).

#include <vector>

#include "Specimen.h"

namespace vrths {

class SpecimenDynamics {
public:
    /// wheelsetAt[w]: where wheel set w's displacement is in the state.
    SpecimenDynamics(const SpecimenDescription& d, const std::vector<int>& wheelsetAt);

    /// From the state s: ds[n + i] = q_i'' [m/s^2, rad/s^2] (ds[n..2n)
    /// overwritten), and ds[at(w) + 1] -= the sum of the forces F of the
    /// elements whose lower point is wheel set w (the wheel set is pushed
    /// by -F; the caller has put there what else acts on it) [N]. The rest
    /// of ds is left alone. Allocates nothing.
    /// kN: the number of coordinates when known at compile time (-1: any).
    template <int kN = -1>
    void accelerations(const double* __restrict s, double* __restrict ds) const {
        const int n = kN >= 0 ? kN : m_n;
        double* Q = ds + n;
        for (int i = 0; i < n; ++i) Q[i] = 0;
        // The upper point is on a body (Specimen.h), the lower one on a body
        // or a wheel set; each point's displacement at s[z] (+ xi s[pz] with
        // a pitch), its rate at s[v] (+ xi s[pv]), its force accumulated in
        // ds[v] (+ xi F in ds[pv]). The elements are grouped by which of
        // their points pitch, so that the common ones run without a branch.
        for (const Element& e : m_bounce) {  // neither point pitches
            const Point &u = e.upper, &l = e.lower;
            const double F = e.k * (s[l.z] - s[u.z]) + e.c * (s[l.v] - s[u.v]);
            ds[u.v] += F;
            ds[l.v] -= F;
        }
        for (const Element& e : m_upperPitch) {  // only the upper point pitches
            const Point &u = e.upper, &l = e.lower;
            const double F =
                e.k * (s[l.z] - (s[u.z] + u.xi * s[u.pz])) + e.c * (s[l.v] - (s[u.v] + u.xi * s[u.pv]));
            ds[u.v] += F;
            ds[u.pv] += u.xi * F;
            ds[l.v] -= F;
        }
        for (const Element& e : m_other) {
            const Point &u = e.upper, &l = e.lower;
            const double F = e.k * (displacement(l, s, l.z, l.pz) - displacement(u, s, u.z, u.pz)) +
                             e.c * (displacement(l, s, l.v, l.pv) - displacement(u, s, u.v, u.pv));
            ds[u.v] += F;
            if (u.pz >= 0) ds[u.pv] += u.xi * F;
            ds[l.v] -= F;
            if (l.pz >= 0) ds[l.pv] -= l.xi * F;
        }
        for (int i = 0; i < n; ++i) Q[i] /= m_inertia[size_t(i)];
    }

private:
    /// A point's displacement index z and rate index v in the state, with
    /// (pz >= 0) the pitch's pz, pv and the point's xi [m].
    struct Point {
        int z = -1, v = -1, pz = -1, pv = -1;
        double xi = 0;
    };
    struct Element {
        Point upper, lower;
        double k = 0, c = 0;  // [N/m], [N*s/m]
    };

    /// s[i] + xi s[p] of a point (s[i] without a pitch).
    static double displacement(const Point& q, const double* s, int i, int p) {
        return p >= 0 ? s[i] + q.xi * s[p] : s[i];
    }

    int m_n = 0;
    std::vector<Element> m_bounce, m_upperPitch, m_other;  // the elements, by their points' pitches
    std::vector<double> m_inertia;  // the mass or pitch inertia of each coordinate [kg, kg*m^2]
};

}  // namespace vrths
