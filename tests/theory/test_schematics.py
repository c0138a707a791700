"""Figures 7 and 8: the drawn geometry, Mohr circle and layer stresses of a case."""

import json

import numpy as np
import pytest

from narrowbackfill.theory import analytic, schematics

STUDY = {"H": 8.5, "b": 3.0, "gamma": 18.0, "phi": 30.0, "delta": 20.0, "q": 0.0}


@pytest.mark.parametrize("phi, delta", [(30.0, 0.0), (30.0, 20.0), (36.0, 25.0), (24.0, 24.0), (40.0, 1.0)])
def test_mohr_circle_through_the_wall_point_gives_equation_5(phi, delta):
    circle = schematics.wall_mohr_circle(phi, delta, 50.0)
    assert circle.K == pytest.approx(float(analytic.lateral_coefficient(phi, delta)), rel=1e-12)
    # The wall point lies on the circle, with tau / sigma_x = tan(delta), and the circle
    # touches the failure line tau = sigma tan(phi).
    assert (circle.sigma_x - circle.centre) ** 2 + circle.tau**2 == pytest.approx(circle.radius**2, rel=1e-12)
    assert circle.tau == pytest.approx(circle.sigma_x * np.tan(np.radians(delta)), rel=1e-12, abs=1e-12)
    assert circle.radius == pytest.approx(circle.centre * np.sin(np.radians(phi)), rel=1e-12)


def test_mohr_circle_refuses_wall_friction_above_soil_friction():
    with pytest.raises(ValueError, match="delta = 35"):
        schematics.wall_mohr_circle(30.0, 35.0, 10.0)


def test_trapezoid_corners_follow_the_slip_plane():
    corners = schematics.trapezoid_vertices(8.5, 3.0, 30.0)
    assert corners["B"] == (0.0, 8.5)
    assert corners["D"][0] == 3.0
    assert corners["D"][1] == pytest.approx(8.5 - 3.0 * np.tan(np.radians(60.0)))
    assert corners["E"] == (0.0, corners["D"][1])


def test_fully_developed_wedge_is_a_triangle_reaching_the_surface():
    corners = schematics.trapezoid_vertices(8.5, 8.0, 30.0)
    assert corners["D"] == pytest.approx((8.5 / np.tan(np.radians(60.0)), 0.0))
    assert corners["C"] == corners["D"]
    assert corners["E"] == corners["A"]


@pytest.mark.parametrize("case", [STUDY, {**STUDY, "b": 1.0, "delta": 10.0}, {**STUDY, "q": 20.0, "phi": 36.0}])
def test_drawn_layers_are_in_equilibrium_with_the_solved_stress(case):
    """The solution's sigma_z, differentiated numerically, balances the forces the figure draws
    on both layers: equations 7 and 11-13 as read in the paper's README."""
    solution = analytic.solve(*(case[key] for key in ("H", "b", "gamma", "phi", "delta", "q")))
    for z in (0.5 * float(solution.h), 0.5 * (case["H"] + float(solution.h))):
        layer = schematics.layer_stresses(z, **case)
        step = 1e-5
        sigma = [float(analytic.vertical_stress(z + sign * step, **case)) for sign in (-1.0, 1.0)]
        numeric = layer._replace(dsigma_z_dz=(sigma[1] - sigma[0]) / (2 * step))
        horizontal, vertical = schematics.layer_residuals(
            numeric, case["gamma"], case["phi"], case["delta"], float(solution.theta_deg)
        )
        scale = case["gamma"] * layer.width
        assert abs(horizontal) < 1e-9 * layer.sigma_x + 1e-12
        assert abs(vertical) < 1e-5 * scale


def test_slip_plane_carries_the_limit_friction():
    normal, shear = schematics.slip_plane_stresses(30.0, 30.0, 60.0)
    assert shear / normal == pytest.approx(np.tan(np.radians(30.0)))
    assert normal == pytest.approx(
        30.0 * np.tan(np.radians(60.0)) / (np.tan(np.radians(60.0)) - np.tan(np.radians(30.0)))
    )


def test_schematic_is_plain_json_with_the_case_solution():
    drawn = schematics.schematic(STUDY)
    text = json.dumps(drawn, allow_nan=False)
    assert json.loads(text)["layers"]["rectangle"]["sigma_n"] is None
    assert drawn["solution"]["theta_deg"] == 60.0
    assert drawn["layers"]["triangle"]["part"] == "triangle"
    assert drawn["mohr"]["K"] == pytest.approx(drawn["solution"]["K"])
