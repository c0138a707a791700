import numpy as np
import pytest
from scipy.optimize import minimize_scalar

from narrowbackfill.theory import analytic, classic
from narrowbackfill.theory.methods import METHODS, get_method

STUDY = dict(H=8.5, b=3.0, gamma=18.0, phi=30.0, delta=20.0)


def test_rankine_resultant_and_height():
    result = classic.rankine(**STUDY)
    assert float(result.K) == pytest.approx(1.0 / 3.0)
    assert float(result.E_h) == pytest.approx(0.5 * 18.0 * 8.5**2 / 3.0)
    assert float(result.h0_over_H) == pytest.approx(1.0 / 3.0)


def test_surcharge_raises_the_rankine_resultant_and_its_height():
    result = classic.rankine(**STUDY, q=10.0)
    assert float(result.E_h) == pytest.approx((0.5 * 18.0 * 8.5**2 + 10.0 * 8.5) / 3.0)
    assert float(result.h0_over_H) > 1.0 / 3.0


def test_coulomb_coefficient_is_the_maximum_of_the_wedge_force():
    phi, delta = np.radians(30.0), np.radians(20.0)

    def thrust(rho):  # horizontal component of the wedge force per gamma H^2 / 2
        return np.sin(rho - phi) / np.cos(rho - phi - delta) / np.tan(rho) * np.cos(delta)

    best = minimize_scalar(
        lambda rho: -thrust(rho), bounds=(phi + 1e-6, np.pi / 2 - 1e-6), method="bounded", options={"xatol": 1e-12}
    )
    assert float(classic.coulomb_coefficient(30.0, 20.0)) == pytest.approx(-best.fun, rel=1e-9)
    assert float(classic.coulomb_slip_angle_deg(30.0, 20.0)) == pytest.approx(np.degrees(best.x), abs=1e-5)


def test_coulomb_without_wall_friction_is_rankine():
    assert float(classic.coulomb_coefficient(30.0, 0.0)) == pytest.approx(1.0 / 3.0, rel=1e-12)
    assert float(classic.coulomb_slip_angle_deg(30.0, 0.0)) == pytest.approx(60.0, rel=1e-12)


def test_full_wedge_width_of_the_rankine_plane():
    assert float(classic.full_wedge_width(8.5, 60.0)) == pytest.approx(8.5 / np.sqrt(3.0))


def test_arching_profile_saturates_at_the_silo_stress():
    z = np.array([0.0, 1.0, 1000.0])
    sigma = classic.arching_lateral_stress(z, 1000.0, 1.0, 18.0, 30.0, 20.0)
    assert sigma[0] == 0.0
    assert sigma[-1] == pytest.approx(18.0 * 1.0 / (2 * np.tan(np.radians(20.0))), rel=1e-12)


def test_arching_is_the_paper_method_without_the_wedge():
    # Above z = h the paper's method is the arching solution itself.
    z = np.linspace(0.0, 3.3, 20)
    np.testing.assert_allclose(
        analytic.lateral_stress(z, **STUDY), classic.arching_lateral_stress(z, **STUDY), rtol=1e-13
    )


def test_arching_resultant_matches_the_integrated_profile():
    from scipy.integrate import quad

    result = classic.arching(**STUDY)
    force = quad(lambda z: float(classic.arching_lateral_stress(z, **STUDY)), 0.0, 8.5, epsrel=1e-12)[0]
    assert float(result.E_h) == pytest.approx(force, rel=1e-10)


@pytest.mark.parametrize("name", sorted(METHODS))
def test_every_method_has_the_same_interface(name):
    method = get_method(name)
    result = method.solve(**STUDY)
    profile = method.lateral_stress(np.linspace(0.0, 8.5, 11), **STUDY)
    assert profile.shape == (11,) and np.isfinite(profile).all()
    assert 0.0 < float(result.h0_over_H) < 1.0
    with pytest.raises(ValueError, match="phi = 95"):
        method.solve(**dict(STUDY, phi=95.0))


def test_unknown_method_is_named():
    with pytest.raises(ValueError, match="method = 'terzaghi' is not one of"):
        get_method("terzaghi")
