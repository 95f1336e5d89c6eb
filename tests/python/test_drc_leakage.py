"""drc's leakage condition (docs/MODEL.md section 16) against the vehicle-bridge run."""
import numpy as np

import vrths

# Tab. 2, the wheel set and the Eq. 5 model, written out (docs/MODEL.md sections 1, 3, 5).
BETA, A_P, V_T, C_TL = 7.8e8, 3.225e-3, 1.116e-3, 2.87e-10
M_T, M_W, KP, VALVE = 578.57, 633.5, 0.25, 0.0024
P_S, RHO = 2.7e7, 860.0
A0_HAT, B3_HAT, T = 815.2483, 1.5213e6, 0.002


def threshold(valve_factor):
    """Lowest C_tl / 2.87e-10 for which the roots of Eq. 16.2 lie in the left half-plane."""
    k_h = 4 * BETA * A_P**2 / V_T
    k_v = 4 * BETA * A_P * valve_factor * VALVE * np.sqrt(P_S / RHO) * KP / V_T
    kappa, a0 = k_v / (B3_HAT * M_T), 4 * BETA * C_TL / V_T
    s, g_l = np.poly1d([1.0, 0.0]), np.poly1d([T, 1.0])

    def stable(f):
        inertia = (M_T + M_W) * (s + f * a0) * g_l - kappa * M_W * (s + A0_HAT)
        return max((s * s * inertia + (k_h * s + k_v) * g_l).r.real) < 0

    fs = np.arange(0.2, 1.5, 0.001)
    return next(f for f in fs if stable(f))


def wheelset_error(leakage_factor, valve_factor):
    v = vrths.vbi(controller="drc", compare_standard=True,
                  **{"table.leakage": leakage_factor * C_TL, "table.valve_gain": valve_factor * VALVE})
    return v.metrics["wheelset_nrms_error_percent"] if v.status == "ok" else float("inf")


def test_the_closed_form_is_the_roots_without_the_filter():
    # Eq. 16.3: f* = (kappa m_w a0_hat + m_eff k_v / k_h) / ((m_t + m_w) a0), the Routh
    # condition D k_h > M k_v of the cubic; 0.596 for Tab. 2, G_L moves it to 0.618.
    k_h = 4 * BETA * A_P**2 / V_T
    k_v = 4 * BETA * A_P * VALVE * np.sqrt(P_S / RHO) * KP / V_T
    kappa = k_v / (B3_HAT * M_T)
    closed = (kappa * M_W * A0_HAT + (M_T + (1 - kappa) * M_W) * k_v / k_h) / ((M_T + M_W) * 4 * BETA * C_TL / V_T)
    assert abs(closed - 0.596) < 0.001
    assert abs(threshold(1.0) - 0.618) < 0.002


def test_drc_oscillates_below_the_leakage_threshold_and_not_above_it():
    # On one plant each, the design nominal: 10 % below the threshold the
    # compensated table oscillates (tens of % to hundreds of % wheel-set error,
    # or a force trip); 20 % above it the error stays within twice the
    # nominal 3.2 %. A 20 % higher valve gain moves the threshold up by about
    # 20 % (kappa in Eq. 16.3, 0.618 -> 0.746), and 10 % below the new one
    # the table oscillates too.
    f1 = threshold(1.0)
    assert wheelset_error(0.9 * f1, 1.0) > 50.0
    assert wheelset_error(1.2 * f1, 1.0) < 6.4
    assert wheelset_error(0.9 * threshold(1.2), 1.2) > 50.0
