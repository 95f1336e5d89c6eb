#include "SpecimenSuspension.h"

#include <stdexcept>

using namespace SimTK;

namespace vrths {

namespace {
/// A Slider along Ground's X from Ground: its q and u are its body's
/// displacement and velocity along X.
bool slidesFromGround(const MobilizedBody& b) {
    return MobilizedBody::Slider::isInstanceOf(b) && b.getParentMobilizedBody().isGround();
}
}  // namespace

SpecimenSuspension::SpecimenSuspension(const SpecimenBodies& bodies, const SpecimenDescription& description,
                                       std::vector<MobilizedBody> carriers) {
    if (int(carriers.size()) != description.numWheelsets())
        throw std::invalid_argument("SpecimenSuspension: one carrier per wheel set");
    for (const MobilizedBody& c : carriers) {
        if (c.isGround()) {
            m_carrierSlider.push_back(-1);
            continue;
        }
        if (!slidesFromGround(c))
            throw std::invalid_argument("SpecimenSuspension: a carrier is Ground or a Slider from Ground");
        m_carrierSlider.push_back(sliderOf(c));
    }
    build(bodies, description);
}

SpecimenSuspension::SpecimenSuspension(const SpecimenBodies& bodies, const SpecimenDescription& description,
                                       const WheelsetMotion& motion)
    : m_motion(&motion) {
    build(bodies, description);
}

int SpecimenSuspension::sliderOf(const MobilizedBody& b) {
    for (size_t i = 0; i < m_sliders.size(); ++i)
        if (m_sliders[i].isSameMobilizedBody(b)) return int(i);
    m_sliders.push_back(b);
    return int(m_sliders.size()) - 1;
}

void SpecimenSuspension::build(const SpecimenBodies& bodies, const SpecimenDescription& d) {
    if (bodies.numBodies() != d.numBodies())
        throw std::invalid_argument("SpecimenSuspension: one Simbody body per body of the description");
    m_wheelsets = d.numWheelsets();
    m_x.assign(size_t(m_wheelsets), 0.0);
    m_v.assign(size_t(m_wheelsets), 0.0);
    const auto end = [&](const SpecimenPoint& p) {
        End e;
        if (p.onWheelset()) {
            e.wheelset = p.wheelset;
        } else if (bodies.pitches(p.body)) {
            e.body = bodies.body(p.body);
            e.station = Vec3(0, -p.xi, 0);  // xi forward along the body's -Y
            e.restX = bodies.restX(p.body);
        } else {
            e.slider = sliderOf(bodies.bounce(p.body));
        }
        return e;
    };
    for (const SpecimenElement& el : d.elements) {
        if (el.upper.onWheelset())
            throw std::invalid_argument("SpecimenSuspension: element " + el.name +
                                        "'s upper point is a body's");
        m_elements.push_back({end(el.upper), end(el.lower), el.stiffness, el.damping});
    }
}

void SpecimenSuspension::realizeModel(State& state) const {
    // Model stage fixes the mobilities' q and u layout: look the indices up once.
    m_q.clear();
    m_u.clear();
    for (const MobilizedBody& b : m_sliders) {
        m_matter = b.getMatterSubsystem().getMySubsystemIndex();
        m_q.push_back(int(b.getFirstQIndex(state)));
        m_u.push_back(int(b.getFirstUIndex(state)));
    }
}

template <class F>
void SpecimenSuspension::forEachElement(const State& state, const double* wx, const double* wv, F&& f) const {
    const Vector& q = m_sliders.empty() ? state.getQ() : state.getQ(m_matter);
    const Vector& u = m_sliders.empty() ? state.getU() : state.getU(m_matter);
    const bool wheelsetsOnly = wx != nullptr;
    if (!wheelsetsOnly) {
        if (m_motion && m_wheelsets > 0) m_motion->wheelsets(state, m_x.data(), m_v.data());
        for (size_t i = 0; i < size_t(m_wheelsets) && !m_motion; ++i) {
            const int s = m_carrierSlider[i];
            m_x[i] = s < 0 ? 0.0 : q[m_q[size_t(s)]];
            m_v[i] = s < 0 ? 0.0 : u[m_u[size_t(s)]];
        }
        wx = m_x.data(), wv = m_v.data();
    }
    const auto along = [&](const End& e, double& x, double& v) {
        if (e.wheelset >= 0) {
            x = wx[e.wheelset];
            v = wv[e.wheelset];
        } else if (e.slider >= 0) {
            x = q[m_q[size_t(e.slider)]];
            v = u[m_u[size_t(e.slider)]];
        } else {
            x = e.body.findStationLocationInGround(state, e.station)[0] - e.restX;
            v = e.body.findStationVelocityInGround(state, e.station)[0];
        }
    };
    for (const Element& el : m_elements) {
        if (wheelsetsOnly && el.lower.wheelset < 0) continue;
        double xu, vu, xl, vl;
        along(el.upper, xu, vu);
        along(el.lower, xl, vl);
        f(el, xl - xu, vl - vu);
    }
}

void SpecimenSuspension::wheelsetForces(const State& state, const double* x, const double* v,
                                        double* F) const {
    for (int i = 0; i < m_wheelsets; ++i) F[i] = 0;
    forEachElement(state, x, v, [F](const Element& el, double D, double Dd) {
        F[el.lower.wheelset] += el.k * D + el.c * Dd;
    });
}

void SpecimenSuspension::calcForce(const State& state, Vector_<SpatialVec>& bodyForces, Vector_<Vec3>&,
                                   Vector& mobilityForces) const {
    const auto apply = [&](const End& e, double F) {
        if (e.wheelset >= 0) {
            // The reaction on the wheel set's carrier; a moved wheel set's
            // goes to the motion's owner (wheelsetForces), Ground's nowhere.
            const int s = m_motion ? -1 : m_carrierSlider[size_t(e.wheelset)];
            if (s >= 0) mobilityForces[m_u[size_t(s)]] += F;
        } else if (e.slider >= 0) {
            mobilityForces[m_u[size_t(e.slider)]] += F;
        } else {
            e.body.applyForceToBodyPoint(state, e.station, Vec3(F, 0, 0), bodyForces);
        }
    };
    forEachElement(state, nullptr, nullptr, [&](const Element& el, double D, double Dd) {
        const double F = el.k * D + el.c * Dd;
        apply(el.upper, F);
        apply(el.lower, -F);
    });
}

Real SpecimenSuspension::calcPotentialEnergy(const State& state) const {
    Real energy = 0;
    forEachElement(state, nullptr, nullptr,
                   [&energy](const Element& el, double D, double) { energy += 0.5 * el.k * D * D; });
    return energy;
}

}  // namespace vrths
