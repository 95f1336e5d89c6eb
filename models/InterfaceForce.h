#pragma once
// The interface force of a table (docs/MODEL.md section 6), the one
// definition the bridge substructure and the OpenFresco server share: the
// table's load cell less its platen's inertia, from the table's own
// readings, for any specimen (no specimen mass is needed).

#include "Signals.h"

namespace vrths {

/// F_L = F_s - m_t a: y's load cell reading less the platen mass m_t [kg]
/// times y's platen acceleration [N], upward on the specimen.
inline double interfaceForce(const Measurement& y, double platenMass) {
    return y.F_actuator - platenMass * y.a_table;
}

}  // namespace vrths
