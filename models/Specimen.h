#pragma once
// The specimens as data: one description of what stands on the tables
// (SpecimenDescription: bodies, spring-damper elements, wheel sets, their
// tables), from which every engine builds its model; a description's linear
// matrices with its wheel sets as inputs, and its modes with the wheel sets
// held fixed (`vrths modes`, docs/MODEL.md sections 2 and 14; the car's
// coordinates and equations: section 14.1). The engines build the
// description twice, independently: as a Simbody multibody system
// (apps/engines: SimbodySpecimen, forces/SpecimenSuspension) and as Eigen
// ODEs (models/SpecimenDynamics, bridge/StandardVbiModel); these matrices
// are the third code the tests hold both against, and the car's and the
// chain's matrices written out by hand (tests/SpecimenOracles.h) the fourth.

#include <Eigen/Dense>
#include <functional>
#include <string>
#include <vector>

#include "Parameters.h"

namespace vrths {

/// A rigid body of a specimen. It bounces along the table axis and, when
/// `pitches`, rotates about its centre in the pitch plane (nose-up
/// positive); a point of it at xi (forward of its centre) moves by
/// z + xi theta (linearized; Simbody moves it by z + xi sin theta).
struct SpecimenBody {
    std::string name;         ///< column stem: "bogie", "carbody", "bogie_1", ...
    double mass = 0;          ///< [kg]
    double pitchInertia = 0;  ///< about its centre [kg*m^2]; 0 without pitch
    bool pitches = false;     ///< has the pitch freedom
    double xi = 0;            ///< its centre along the vehicle, forward [m] (drawing, modes)
    int level = 0;            ///< its rank above the wheel sets, 1 = on them (drawing)
};

/// A point a suspension element acts at: on body `body` at xi from its
/// centre, or (body < 0) wheel set `wheelset` (xi unused: a wheel set is
/// a point on its table or the track).
struct SpecimenPoint {
    int body = -1;
    int wheelset = -1;
    double xi = 0;  ///< [m] forward of the body's centre
    bool onWheelset() const { return body < 0; }
};

/// A linear spring and viscous damper acting along the table axis between
/// an upper point (on a body) and a lower one (a body or a wheel set). With
/// D = (lower point's displacement) - (upper point's), the element's force
/// F = k D + c D' pushes the upper point by +F and the lower one by -F.
struct SpecimenElement {
    std::string name;  ///< "primary_1", "secondary_2", "suspension_1" ...
    SpecimenPoint upper, lower;
    double stiffness = 0;  ///< k [N/m]
    double damping = 0;    ///< c [N*s/m]
};

/// A wheel set: a point mass fixed on its table's platen in the lab (rigid
/// contact), or on the track in the standard model.
struct SpecimenWheelset {
    double mass = 0;    ///< m_w [kg]
    int table = 0;      ///< the table it stands on (0-based)
    double offset = 0;  ///< its distance behind the first wheel set along the track [m]
    double xi = 0;      ///< along the vehicle, forward [m]
    double weight = 0;  ///< the static load it carries, wheel set included, per g [kg]
};

/// A linear spring and viscous damper from table `table`'s platen (the
/// benchmark's rod) to the ground: the force -k x - c x' on it, x the
/// platen's displacement (the RTHS benchmark's specimen, k_e and c_e).
struct SpecimenAnchor {
    std::string name;  ///< "spring"
    int table = 0;
    double stiffness = 0;  ///< k [N/m]
    double damping = 0;    ///< c [N*s/m]
};

/// One description of what stands on the tables, from which every engine
/// builds its model (Simbody plant and standard model, Eigen reference and
/// standard model, the substructure, the drawer). Coordinates q: each body
/// in order, its bounce z [m] then, when it pitches, its pitch theta [rad],
/// upward and nose-up positive, from static equilibrium (recumbent: no
/// gravity acts in the lab). A third kind of vehicle is one more describer.
struct SpecimenDescription {
    SpecimenKind kind = SpecimenKind::Off;
    int tables = 1;
    std::vector<SpecimenBody> bodies;
    std::vector<SpecimenElement> elements;
    std::vector<SpecimenWheelset> wheelsets;
    std::vector<SpecimenAnchor> anchors;

    int numBodies() const { return int(bodies.size()); }
    int numWheelsets() const { return int(wheelsets.size()); }
    int numCoordinates() const;
    /// Index in q of body b's bounce, and of its pitch (-1 without).
    int bounceIndex(int body) const;
    int pitchIndex(int body) const;
    /// The wheel sets on table j, in order.
    std::vector<int> wheelsetsOnTable(int table) const;
    /// The lever of each coordinate (1 for a bounce; for a pitch, the
    /// largest |xi| of an element point on that body) [m].
    std::vector<double> levers() const;
    /// x_<name> / theta_<name> of each coordinate (recorded columns: a_ /
    /// alpha_ for the accelerations).
    std::vector<std::string> coordinateNames() const;
};

/// The description of plant.specimen: the quarter vehicle (its chain, one
/// wheel set on the one table: Tab. 1), the car on plant.tables tables
/// (bodies carbody, bogie_1, bogie_2 bouncing and pitching; primaries
/// wheel set i -> bogie i/2 at +-l_t, secondaries bogie j -> body at
/// s_j l_c), the benchmark's spring (its m_e a wheel set on the one table,
/// k_e and c_e an anchor of that table to the ground; no body), or nothing
/// (the bare table: no body, no wheel set).
SpecimenDescription describeSpecimen(const PlantParams& plant);

/// M q'' + C q' + K q = K_w z_w + C_w z_w' of a specimen (SI: kg, kg*m^2,
/// N/m, N*s/m, N*m/rad ...), its coordinates' names and the lever arm that
/// turns each coordinate into a suspension-point displacement (1 for a
/// displacement, l for a pitch angle acting at l) [m].
struct SpecimenMatrices {
    Eigen::MatrixXd M, K, C, Kw, Cw;
    std::vector<std::string> coordinates;  ///< e.g. z_c, theta_c, ...
    std::vector<double> lever;             ///< [m] (1 for a displacement)
};

/// M, K, C, K_w, C_w of a description, assembled element by element from
/// the energy 1/2 k D^2 (and the dampers' 1/2 c D'^2) with D linear in q
/// and z_w.
SpecimenMatrices specimenMatrices(const SpecimenDescription& d);

/// Each wheel set's offset behind the first along the car, d_i = xi_1 - xi_i [m].
std::vector<double> carAxleOffsets(const CarParams& car);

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

/// The modes of M, K, C (wheel sets fixed), ordered by frequency: the
/// undamped f_n, the damping ratio of the mode's two damped eigenvalues (the
/// two whose displacements correlate best, mass-weighted, with phi_n) and
/// the shape, as docs/MODEL.md section 14.4 defines them. symmetries:
/// commuting involutions P (signed permutations) with P M = M P, P K = K P,
/// P C = C P, in whose joint eigenspaces the analysis runs (modes of equal
/// frequency come out as the symmetries' own shapes; within one eigenspace
/// the frequencies are assumed distinct). label(shape) names a mode.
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
