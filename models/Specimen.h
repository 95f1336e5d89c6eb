#pragma once
// The specimens as data: the linear description of the quarter vehicle's
// chain and of the whole car with their wheel sets as inputs, and their
// modes with the wheel sets held fixed (`vrths modes`, docs/MODEL.md
// sections 2 and 14). The engines build the same description twice,
// independently: as a Simbody multibody system (apps/engines) and as Eigen
// ODEs (models/CarReferenceModel, bridge/CarStandardModel); these matrices
// are the third code the tests hold both against.
//
// The car (docs/MODEL.md section 14.1). Coordinates, upward and nose-up
// positive, from static equilibrium (the recumbent car has no gravity):
//   q = [z_c, theta_c, z_t1, theta_t1, z_t2, theta_t2]
// body bounce and pitch, front bogie (at xi = +l_c), rear bogie (xi = -l_c);
// a point of a body at xi (forward positive) moves by z + xi theta. Wheel
// sets, front to rear, at xi = l_c + l_t, l_c - l_t, -l_c + l_t, -l_c - l_t:
//   z_w = [z_w1, z_w2, z_w3, z_w4]
// Suspension deflections and forces (upward on the upper body):
//   D1_i = z_wi - z_t,j(i) - r_i l_t theta_t,j(i),  F1_i = k1 D1_i + c1 D1_i'
//   D2_j = z_tj - z_c - s_j l_c theta_c,           F2_j = k2 D2_j + c2 D2_j'
// (r = +1, -1, +1, -1; j(i) = 1, 1, 2, 2; s = +1, -1), so that
//   M q'' + C q' + K q = K_w z_w + C_w z_w',   F1 = k1 (z_w - E q) + c1 (z_w' - E q')
// with M = diag(m_c, J_c, m_t, J_t, m_t, J_t), E the 4x6 map of q to the
// axle-box points, K_w = k1 E^T, C_w = c1 E^T (K and C: MODEL.md 14.1).
//
// The quarter vehicle: q = the chain's masses, wheel set upward (Tab. 1:
// bogie, car body), z_w its one wheel set.

#include <Eigen/Dense>
#include <functional>
#include <string>
#include <vector>

#include "Parameters.h"

namespace vrths {

/// M q'' + C q' + K q = K_w z_w + C_w z_w' of a specimen (SI: kg, kg*m^2,
/// N/m, N*s/m, N*m/rad ...), its coordinates' names and the lever arm that
/// turns each coordinate into a suspension-point displacement (1 for a
/// displacement, l for a pitch angle acting at l) [m].
struct SpecimenMatrices {
    Eigen::MatrixXd M, K, C, Kw, Cw;
    std::vector<std::string> coordinates;  ///< e.g. z_c, theta_c, ...
    std::vector<double> lever;             ///< [m] (1 for a displacement)
};

/// The car with its four wheel sets as inputs.
SpecimenMatrices carMatrices(const CarParams& car);
/// E (4x6): the axle-box points' displacements E q of the car's bogies.
Eigen::Matrix<double, 4, 6> carAxleBoxMap(const CarParams& car);
/// The chain of the quarter vehicle with its wheel set as the input.
SpecimenMatrices quarterMatrices(const VehicleParams& vehicle);

/// Longitudinal position xi of each wheel set on the car (forward positive)
/// and its offset behind the first, d_i = xi_1 - xi_i [m].
std::vector<double> carWheelsetPositions(const CarParams& car);
std::vector<double> carAxleOffsets(const CarParams& car);

/// The wheel sets on table j (0-based) with `tables` tables: 4 -> {j},
/// 2 -> {2j, 2j+1}, 1 -> {0, 1, 2, 3}.
std::vector<int> wheelsetsOnTable(int tables, int table);

/// G (4x4): the mean over each table's wheel sets, G(a, b) = 1/n_j for
/// wheel sets a and b on the same table j of n_j (I for 4 tables); the
/// platens' motion z_w = G y of the axles' track y, G G = G.
Eigen::Matrix4d tableMeans(int tables);

/// One mode of a specimen with its wheel sets held fixed.
struct SpecimenMode {
    double frequencyHz = 0;   ///< undamped natural frequency, eig(M^-1 K) [Hz]
    double dampingRatio = 0;  ///< of the mode's damped eigenvalues (header of specimenModes) [-]
    bool overdamped = false;  ///< its damped eigenvalues are two real roots
    std::string label;        ///< "body bounce", "bogie pitch, anti-phase", ...
    /// The undamped mode shape in the coordinates' units (m, rad), scaled so
    /// that the largest suspension-point displacement (coordinate x lever)
    /// is +1.
    std::vector<double> shape;
};

/// The modes of M, K, C (wheel sets fixed), ordered by frequency.
///   frequency: the undamped f_n of K phi = w^2 M phi.
///   damping ratio: from the two damped eigenvalues of the state matrix
///     [[0, I], [-M^-1 K, -M^-1 C]] that belong to mode n (the two whose
///     eigenvectors' displacements correlate best, mass-weighted, with
///     phi_n): a complex pair gives zeta = -Re(lambda)/|lambda|, two real
///     roots (overdamped) zeta = -(l1 + l2)/(2 sqrt(l1 l2)), exact for one
///     degree of freedom.
///   symmetries: commuting involutions P (signed permutations, P^2 = I)
///     with P M = M P, P K = K P, P C = C P (the car's front-rear mirror,
///     its bogies' pitch reversal), or none. The analysis runs in their
///     joint eigenspaces separately (the car: the four blocks of MODEL.md
///     14.3), so that modes of equal frequency (the car's two bogie-pitch
///     modes) come out as the symmetries' own in-phase and anti-phase
///     shapes, never as mixtures; within one eigenspace the frequencies are
///     assumed distinct.
///   label(shape): names a mode from its scaled shape.
std::vector<SpecimenMode> specimenModes(const SpecimenMatrices& m,
                                        const std::vector<Eigen::MatrixXd>& symmetries,
                                        const std::function<std::string(const std::vector<double>&)>& label);

/// The car's modes, labelled by their shapes (body bounce, body pitch,
/// bogie bounce / bogie pitch, in phase / anti-phase).
std::vector<SpecimenMode> carModes(const CarParams& car);
/// The quarter vehicle's modes, labelled "<mass> bounce" after the mass
/// that moves most (Tab. 1: carbody bounce, bogie bounce).
std::vector<SpecimenMode> quarterModes(const VehicleParams& vehicle);

/// The frequency Zeng et al. 2014 (Table 1) print for a mode of the default
/// car, by our label (body bounce 0.75, body pitch 0.84, bogie bounce 6.00,
/// bogie pitch 7.10 Hz); NaN for another label.
double publishedCarFrequencyHz(const std::string& label);

}  // namespace vrths
