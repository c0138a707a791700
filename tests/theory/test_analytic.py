import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from scipy.integrate import quad

from narrowbackfill.theory import analytic, classic

STUDY = dict(H=8.5, b=3.0, gamma=18.0, phi=30.0, delta=20.0)


def quadrature(H, b, gamma, phi, delta, q=0.0):
    """E_h and M by adaptive quadrature of sigma_x(z), split at z = h."""
    result = analytic.solve(H, b, gamma, phi, delta, q)
    h = float(result.h)
    pieces = [(0.0, h), (h, H)] if h > 0 else [(0.0, H)]

    def sigma(z):
        return float(analytic.lateral_stress(z, H, b, gamma, phi, delta, q))

    force = sum(quad(sigma, a, c, epsabs=0, epsrel=1e-12, limit=500)[0] for a, c in pieces)
    moment = sum(quad(lambda z: sigma(z) * (H - z), a, c, epsabs=0, epsrel=1e-12, limit=500)[0] for a, c in pieces)
    return result, force, moment


@pytest.mark.parametrize(
    "case",
    [
        dict(STUDY),
        dict(STUDY, b=2.0),
        dict(H=4.0, b=1.2, gamma=17.658, phi=37.0, delta=10.0),
        dict(H=1.0, b=1.02, gamma=15.4, phi=34.0, delta=17.0),
        dict(STUDY, b=10.0),
        dict(STUDY, delta=0.0),
        dict(STUDY, phi=30.0, delta=30.0),
        dict(STUDY, phi=19.8, delta=19.8),
        dict(STUDY, b=1e-4 * 8.5),
        dict(STUDY, q=25.0),
        dict(STUDY, phi=60.0, delta=55.0, q=5.0),
    ],
)
def test_closed_form_resultant_matches_quadrature_of_the_profile(case):
    result, force, moment = quadrature(**case)
    assert float(result.E_h) == pytest.approx(force, rel=1e-9)
    assert float(result.M) == pytest.approx(moment, rel=1e-9)


def test_coefficient_reduces_to_rankine_at_zero_wall_friction():
    phi = np.linspace(1.0, 89.0, 200)
    assert analytic.lateral_coefficient(phi, 0.0) == pytest.approx(classic.rankine_coefficient(phi), rel=1e-14)


def test_coefficient_matches_equation_5_as_printed():
    phi, delta = np.radians(30.0), np.radians(20.0)
    s2, t2 = np.sin(phi) ** 2, np.tan(delta) ** 2
    printed = ((s2 + 1) - np.sqrt((s2 + 1) ** 2 - (1 - s2) * (4 * t2 - s2 + 1))) / (4 * t2 - s2 + 1)
    assert float(analytic.lateral_coefficient(30.0, 20.0)) == pytest.approx(printed, rel=1e-13)


def test_wedge_coefficient_matches_equation_13_as_printed():
    phi, delta = np.radians(30.0), np.radians(20.0)
    theta = np.pi / 4 + phi / 2
    K = analytic.lateral_coefficient(30.0, 20.0)
    t, p, d = np.tan(theta), np.tan(phi), np.tan(delta)
    printed = 1 - K * (d * t + (t + p * t**2) / (t - p))
    assert float(analytic.wedge_coefficient(30.0, 20.0)) == pytest.approx(printed, rel=1e-13)


def test_zero_wall_friction_is_rankine_exactly():
    z = np.linspace(0.0, 8.5, 101)
    for b in (0.5, 3.0, 20.0):
        sigma = analytic.lateral_stress(z, 8.5, b, 18.0, 30.0, 0.0)
        np.testing.assert_allclose(sigma, 18.0 * z / 3.0, rtol=1e-13, atol=1e-13)
        result = analytic.solve(8.5, b, 18.0, 30.0, 0.0)
        assert float(result.h0_over_H) == pytest.approx(1.0 / 3.0, rel=1e-13)
        assert float(result.b0) == 0.0


def test_results_are_continuous_as_wall_friction_vanishes():
    exact = analytic.solve(8.5, 3.0, 18.0, 30.0, 0.0)
    near = analytic.solve(8.5, 3.0, 18.0, 30.0, 1e-7)
    for field in ("K", "h", "E_h", "M", "h0", "h0_over_H"):
        assert float(getattr(near, field)) == pytest.approx(float(getattr(exact, field)), rel=1e-6)
    # Away from the heel (where any delta > 0 makes sigma_x vanish like r^p) the profile too.
    z = np.linspace(0.0, 8.5, 200)[:-1]
    np.testing.assert_allclose(
        analytic.lateral_stress(z, 8.5, 3.0, 18.0, 30.0, 1e-7),
        analytic.lateral_stress(z, 8.5, 3.0, 18.0, 30.0, 0.0),
        rtol=1e-6,
        atol=1e-12,
    )


def test_wall_friction_equal_to_soil_friction_is_finite():
    for phi in (10.0, 19.8, 30.0, 45.0, 80.0):
        result = analytic.solve(8.5, 3.0, 18.0, phi, phi)
        assert all(np.isfinite(np.asarray(value)).all() for value in result)
        assert float(analytic.lateral_coefficient(phi, phi)) > 0


def test_wedge_coefficient_minus_one_is_regular():
    from scipy.optimize import brentq

    phi_at_minus_one = brentq(lambda p: float(analytic.wedge_coefficient(p, p)) + 1.0, 15.0, 25.0, xtol=1e-14)
    assert 19.0 < phi_at_minus_one < 20.5
    # At b0 = -1 equation 14's exponent vanishes; the limit is sigma_z = r (sigma_h - gamma u_h ln r).
    H, b, gamma = 8.5, 3.0, 18.0
    result = analytic.solve(H, b, gamma, phi_at_minus_one, phi_at_minus_one)
    h = float(result.h)
    wedge_height = H - h
    z = np.linspace(h, H, 41)[1:-1]
    r = (H - z) / wedge_height
    sigma_h = float(analytic.vertical_stress(h, H, b, gamma, phi_at_minus_one, phi_at_minus_one))
    limit = r * (sigma_h - gamma * wedge_height * np.log(r))
    np.testing.assert_allclose(
        analytic.vertical_stress(z, H, b, gamma, phi_at_minus_one, phi_at_minus_one), limit, rtol=1e-10
    )
    result, force, _ = quadrature(8.5, 3.0, 18.0, phi_at_minus_one, phi_at_minus_one)
    assert float(result.E_h) == pytest.approx(force, rel=1e-9)


def test_fully_developed_wedge_has_no_upper_rectangle():
    result = analytic.solve(8.5, 8.0, 18.0, 30.0, 20.0)
    assert float(result.h) == 0.0
    assert float(result.E_h) == pytest.approx(float(classic.full_width(8.5, 1.0, 18.0, 30.0, 20.0).E_h), rel=1e-14)


def test_extreme_aspect_ratios_stay_finite():
    for H, b in ((8.5, 1e-4 * 8.5), (1e5, 1.0), (1.0, 1e6), (1e-3, 1e3), (8.5, 1e-300)):
        result = analytic.solve(H, b, 18.0, 30.0, 20.0)
        assert all(np.isfinite(np.asarray(value)).all() for value in result), (H, b)
        assert np.isfinite(analytic.lateral_stress(np.linspace(0, H, 11), H, b, 18.0, 30.0, 20.0)).all()


def test_narrow_fill_approaches_the_silo_limit():
    # b -> 0: sigma_x saturates at gamma b / (2 tan delta) nearly everywhere, so h0 -> H/2.
    result = analytic.solve(8.5, 1e-4 * 8.5, 18.0, 30.0, 20.0)
    assert float(result.h0_over_H) == pytest.approx(0.5, abs=1e-3)
    silo = 18.0 * 1e-4 * 8.5 / (2 * np.tan(np.radians(20.0)))
    assert float(result.E_h) == pytest.approx(silo * 8.5, rel=1e-3)


def test_surcharge_sets_the_vertical_stress_at_the_surface():
    assert float(analytic.vertical_stress(0.0, 8.5, 3.0, 18.0, 30.0, 20.0, q=12.0)) == pytest.approx(12.0)
    with_q = analytic.solve(8.5, 3.0, 18.0, 30.0, 20.0, q=12.0)
    without = analytic.solve(8.5, 3.0, 18.0, 30.0, 20.0)
    assert float(with_q.E_h) > float(without.E_h)


def test_million_parameter_sets_in_one_call():
    rng = np.random.default_rng(1)
    n = 1_000_000
    H, b, phi = rng.uniform(1.0, 20.0, n), rng.uniform(0.1, 10.0, n), rng.uniform(5.0, 60.0, n)
    delta = phi * rng.uniform(0.0, 1.0, n)
    result = analytic.solve(H, b, 18.0, phi, delta)
    assert result.E_h.shape == (n,)
    assert np.isfinite(result.E_h).all() and np.isfinite(result.h0_over_H).all()
    for i in (0, 12345, n - 1):
        single = analytic.solve(H[i], b[i], 18.0, phi[i], delta[i])
        assert float(single.E_h) == pytest.approx(result.E_h[i], rel=1e-14)


def test_broadcast_agrees_with_scalar_evaluation():
    widths = np.array([1.0, 2.0, 3.5, 8.0])
    vector = analytic.solve(8.5, widths, 18.0, 30.0, 20.0)
    for i, b in enumerate(widths):
        scalar = analytic.solve(8.5, b, 18.0, 30.0, 20.0)
        assert float(scalar.E_h) == vector.E_h[i]
        assert float(scalar.h0_over_H) == vector.h0_over_H[i]


@pytest.mark.parametrize(
    "arguments, message",
    [
        (dict(STUDY, H=0.0), "H = 0 is outside the allowed range (0, inf) m"),
        (dict(STUDY, b=-1.0), "b = -1 is outside the allowed range (0, inf] m"),
        (dict(STUDY, gamma=-18.0), "gamma = -18 is outside the allowed range (0, inf) kN/m3"),
        (dict(STUDY, phi=95.0), "phi = 95 is outside the allowed range (0, 90) deg"),
        (dict(STUDY, phi=0.0, delta=0.0), "phi = 0 is outside the allowed range (0, 90) deg"),
        (dict(STUDY, delta=-1.0), "delta = -1 is outside the allowed range [0, phi] deg"),
        (dict(STUDY, delta=35.0), "delta = 35 is outside the allowed range [0, phi] deg with phi = 30"),
        (dict(STUDY, q=-1.0), "q = -1 is outside the allowed range [0, inf) kPa"),
        (dict(STUDY, b=float("nan")), "b = nan"),
    ],
)
def test_invalid_input_names_parameter_value_and_range(arguments, message):
    with pytest.raises(ValueError) as error:
        analytic.solve(**arguments)
    assert message in str(error.value)


def test_invalid_depth_is_refused():
    with pytest.raises(ValueError, match="0 <= z <= H"):
        analytic.lateral_stress(9.0, **STUDY)


valid = st.tuples(
    st.floats(0.1, 50.0),  # H
    st.floats(1e-3, 100.0),  # b / H
    st.floats(1.0, 30.0),  # gamma
    st.floats(1.0, 85.0),  # phi
    st.floats(0.0, 1.0),  # delta / phi
    st.floats(0.0, 100.0),  # q
)


@given(valid)
def test_profile_is_non_negative_and_continuous_at_h(parameters):
    H, ratio, gamma, phi, fraction, q = parameters
    b, delta = ratio * H, fraction * phi
    result = analytic.solve(H, b, gamma, phi, delta, q)
    z = np.linspace(0.0, H, 257)
    sigma = analytic.lateral_stress(z, H, b, gamma, phi, delta, q)
    assert np.isfinite(sigma).all() and (sigma >= 0).all()
    h = float(result.h)
    if 0 < h < H:
        above = float(analytic.lateral_stress(h * (1 - 1e-12), H, b, gamma, phi, delta, q))
        below = float(analytic.lateral_stress(min(h * (1 + 1e-12), H), H, b, gamma, phi, delta, q))
        at = float(analytic.lateral_stress(h, H, b, gamma, phi, delta, q))
        assert below == pytest.approx(at, rel=1e-8, abs=1e-12)
        assert above == pytest.approx(at, rel=1e-8, abs=1e-12)
    assert 0.0 < float(result.h0_over_H) < 1.0


@given(valid)
def test_full_width_value_once_the_wedge_is_fully_developed(parameters):
    H, _, gamma, phi, fraction, q = parameters
    delta = fraction * phi
    b = H / np.tan(np.radians(45 + phi / 2)) * 1.0001
    narrow = analytic.solve(H, b, gamma, phi, delta, q)
    wide = classic.full_width(H, b, gamma, phi, delta, q)
    assert float(narrow.h) == 0.0
    assert float(narrow.E_h) == pytest.approx(float(wide.E_h), rel=1e-12)


@given(st.floats(1.0, 85.0), st.floats(0.01, 1.0), st.floats(0.0, 50.0))
def test_very_narrow_fill_force_is_proportional_to_width(phi, fraction, q):
    delta = fraction * phi
    small = analytic.solve(8.5, 1e-6, 18.0, phi, delta, 0.0)
    smaller = analytic.solve(8.5, 0.5e-6, 18.0, phi, delta, 0.0)
    assert float(small.E_h) / float(smaller.E_h) == pytest.approx(2.0, rel=1e-3)
    assert float(small.h0_over_H) == pytest.approx(0.5, abs=1e-3)


def test_narrow_fill_may_exceed_full_width_slightly_near_the_transition():
    # What the model does not guarantee: E_h need not rise monotonically with b up to the
    # full-width value. Near the transition, with delta close to phi, it overshoots a little.
    phi, delta, H = 40.0, 40.0, 8.5
    transition = H / np.tan(np.radians(45 + phi / 2))
    widths = np.linspace(0.6, 1.0, 400) * transition
    E = analytic.solve(H, widths, 18.0, phi, delta).E_h
    full = float(classic.full_width(H, 1.0, 18.0, phi, delta).E_h)
    assert E.max() > full
    assert E.max() < 1.01 * full


# --- the method with each wall's own friction ------------------------------------------


@pytest.mark.parametrize(
    "case",
    [
        dict(STUDY, delta_stable=3.0),
        dict(STUDY, b=2.0, delta_stable=0.0),
        dict(STUDY, b=1e-4 * 8.5, delta_stable=10.0),
        dict(H=4.0, b=1.2, gamma=17.658, phi=37.0, delta=10.0, delta_stable=25.0),
        dict(STUDY, delta=0.0, delta_stable=15.0),
        dict(STUDY, q=25.0, delta_stable=7.0),
        dict(STUDY, b=10.0, delta_stable=1.0),
    ],
)
def test_two_wall_resultant_matches_quadrature_of_its_profile(case):
    result = analytic.solve_two_walls(**case)
    H, h = case["H"], float(result.h)
    pieces = [(0.0, h), (h, H)] if h > 0 else [(0.0, H)]
    arguments = {key: value for key, value in case.items() if key != "H"}

    def sigma(z):
        return float(analytic.lateral_stress_two_walls(z, H, **arguments))

    force = sum(quad(sigma, a, c, epsabs=0, epsrel=1e-12, limit=500)[0] for a, c in pieces)
    moment = sum(quad(lambda z: sigma(z) * (H - z), a, c, epsabs=0, epsrel=1e-12, limit=500)[0] for a, c in pieces)
    assert float(result.E_h) == pytest.approx(force, rel=1e-9)
    assert float(result.M) == pytest.approx(moment, rel=1e-9)


@given(
    st.floats(0.5, 10.0),
    st.floats(5.0, 60.0),
    st.floats(0.0, 1.0),
)
def test_two_walls_with_equal_friction_is_the_paper_method(b, phi, fraction):
    delta = phi * fraction
    one = analytic.solve(8.5, b, 18.0, phi, delta)
    two = analytic.solve_two_walls(8.5, b, 18.0, phi, delta, delta)
    for a, c in zip(one, two):
        assert float(c) == pytest.approx(float(a), rel=1e-14, abs=1e-300)


def test_less_friction_on_the_stable_wall_arches_less_and_pushes_more():
    values = [float(analytic.solve_two_walls(8.5, 3.0, 18.0, 30.0, 20.0, d).E_h) for d in (0.0, 5.0, 10.0, 20.0, 30.0)]
    assert all(a > c for a, c in zip(values, values[1:]))


def test_the_stable_wall_does_not_touch_a_fully_developed_wedge():
    # b tan(theta) >= H: no upper rectangle, so the stable wall's friction cannot matter.
    a = analytic.solve_two_walls(8.5, 8.0, 18.0, 30.0, 20.0, 0.0)
    c = analytic.solve_two_walls(8.5, 8.0, 18.0, 30.0, 20.0, 30.0)
    assert float(a.E_h) == float(c.E_h) and float(a.h0) == float(c.h0)


def test_two_wall_silo_limit_shares_the_friction_between_the_walls():
    # b -> 0: sigma_z saturates at gamma b / (K (tan delta + tan delta_stable)).
    b, delta, stable = 1e-4 * 8.5, 20.0, 5.0
    result = analytic.solve_two_walls(8.5, b, 18.0, 30.0, delta, stable)
    silo = 18.0 * b / (np.tan(np.radians(delta)) + np.tan(np.radians(stable)))
    assert float(result.E_h) == pytest.approx(silo * 8.5, rel=1e-3)


def test_stable_wall_friction_above_phi_is_refused_by_name():
    with pytest.raises(ValueError, match=r"delta_stable = 31 is outside the allowed range \[0, phi\] deg"):
        analytic.solve_two_walls(8.5, 3.0, 18.0, 30.0, 20.0, 31.0)
    with pytest.raises(ValueError, match="delta_stable = -1"):
        analytic.solve_two_walls(8.5, 3.0, 18.0, 30.0, 20.0, -1.0)
