"""Tests of narrowbackfill.runs.slip_surface on synthetic displacement fields.

Every field is generated here: disc centres uniformly at random in the box (a Poisson
point set, radius 0.03-0.05 m, about 0.85 solid fraction worth of discs), H = 8.5 m over a
0.5 m fixed cushion, wall displacement 8.5 mm (0.1 % H). "Block" fields move the particles
above z = start + x tan(theta) (z above the heel) by about one wall displacement towards
the wall and down, the others not at all, both with Gaussian noise.
"""

import json
import math

import numpy as np
import pytest

from narrowbackfill.runs import slip_surface

H = 8.5
CUSHION = 0.5
WALL = 0.0085


def make_field(
    b,
    theta_deg=60.0,
    start=0.0,
    seed=0,
    noise=0.1,
    surface_rattlers=0.05,
    bulk_rattlers=0.0,
    kind="block",
    ramp_m=None,
    solid_fraction=0.85,
):
    """Synthetic field.npz content (see the module docstring)."""
    rng = np.random.default_rng(seed)
    r_min, r_max = 0.03, 0.05
    mean_sq = (r_min**2 + r_min * r_max + r_max**2) / 3.0
    n = int(solid_fraction * b * (H + CUSHION) / (math.pi * mean_sq))
    radius = rng.uniform(r_min, r_max, n)
    x = rng.uniform(radius, b - radius)
    y = rng.uniform(radius, H + CUSHION)
    z = y - CUSHION
    fixed = y < CUSHION
    t = math.radians(theta_deg)
    d = z * math.cos(t) - (x * math.sin(t) + start * math.cos(t))  # distance above the line
    u = np.zeros((n, 2))
    if kind == "block":
        level = (d > 0).astype(float)
    elif kind == "ramp":  # linear transition of width ramp_m across the line
        level = np.clip(0.5 + d / ramp_m, 0.0, 1.0)
    elif kind == "fan":  # transition widening upwards: 0.05 m at the heel, 1.1 m at z = 7 m
        width = 0.05 + 0.15 * np.clip(z, 0.0, None)
        level = np.clip(0.5 + d / width, 0.0, 1.0)
    elif kind == "xgradient":
        level = 1.0 - x / b
    elif kind == "all":
        level = np.ones(n)
    elif kind == "none":
        level = np.zeros(n)
    else:
        raise ValueError(kind)
    u[:, 0] = -WALL * level
    u[:, 1] = -0.6 * WALL * level
    u += rng.normal(0.0, noise * WALL, (n, 2))
    # the cushion: fixed, but given a large displacement that would spoil a fit using it
    u[fixed] = [-WALL, -0.6 * WALL]

    def scramble(index):
        angle = rng.uniform(0.0, 2.0 * math.pi, len(index))
        size = rng.uniform(0.01, 0.05, len(index))  # centimetres
        u[index] = np.c_[np.cos(angle), np.sin(angle)] * size[:, None]

    if surface_rattlers:
        top = np.flatnonzero(~fixed & (z > H - 0.3))
        scramble(rng.choice(top, int(surface_rattlers * len(top)), replace=False))
    if bulk_rattlers:
        bulk = np.flatnonzero(~fixed)
        scramble(rng.choice(bulk, int(bulk_rattlers * len(bulk)), replace=False))
    return {
        "id": np.arange(n),
        "position0": np.c_[x, y],
        "displacement": u,
        "radius": radius,
        "fixed": fixed,
        "layer": np.zeros(n, dtype=np.int64),
        "wall_displacement": WALL,
    }


def extract(field, b, **kwargs):
    kwargs.setdefault("n_bootstrap", 30)
    return slip_surface.extract_slip_surface(field, b, H, CUSHION, **kwargs)


def true_end(b, theta_deg, start):
    return slip_surface.line_geometry(theta_deg, start, b, H)


# --- small functions ------------------------------------------------------------------


def test_classify_moving_threshold_and_component():
    u = np.array([[-0.0085, 0.0], [-0.004, 0.0], [0.0, -0.005], [0.0, 0.0], [0.002, 0.0]])
    assert slip_surface.classify_moving(u, 0.0085).tolist() == [True, False, True, False, False]
    assert slip_surface.classify_moving(u, 0.0085, threshold=0.4).tolist() == [True, True, True, False, False]
    # towards the wall only: settling (-y) and motion away from the wall do not count
    assert slip_surface.classify_moving(u, 0.0085, component="x").tolist() == [True, False, False, False, False]
    s = slip_surface.normalised_displacement(u, 0.0085)
    assert s[0] == pytest.approx(1.0)


@pytest.mark.parametrize("wall", [0.0, -1.0, float("nan")])
def test_normalised_displacement_rejects_bad_wall(wall):
    with pytest.raises(ValueError, match="wall_displacement_m"):
        slip_surface.normalised_displacement(np.zeros((3, 2)), wall)


def test_normalised_displacement_rejects_bad_component():
    with pytest.raises(ValueError, match="component"):
        slip_surface.normalised_displacement(np.zeros((3, 2)), 1.0, component="y")


def test_knn_median_ignores_isolated_outliers():
    rng = np.random.default_rng(1)
    pos = rng.uniform(0.0, 1.0, (2000, 2))
    values = np.zeros(2000)
    values[::50] = 5.0  # 2 % isolated rattlers
    filtered = slip_surface.knn_median(pos, values, 9)
    assert np.count_nonzero(filtered > 0.5) == 0
    # and a sharp edge survives: the half x > 0.5 moving
    values = (pos[:, 0] > 0.5).astype(float)
    filtered = slip_surface.knn_median(pos, values, 9)
    assert np.mean((filtered > 0.5) == (pos[:, 0] > 0.5)) > 0.97


def test_line_geometry_cases():
    narrow = slip_surface.line_geometry(60.0, 0.0, 2.0, H)
    assert narrow["ends_on"] == "stable_wall"
    assert narrow["end_height_m"] == pytest.approx(2.0 * math.tan(math.radians(60.0)))
    assert narrow["end_x_m"] == 2.0 and narrow["start_x_m"] == 0.0
    wide = slip_surface.line_geometry(60.0, 0.5, 8.0, H)
    assert wide["ends_on"] == "surface" and wide["end_height_m"] == H
    assert wide["end_x_m"] == pytest.approx(8.0 / math.tan(math.radians(60.0)))
    below = slip_surface.line_geometry(45.0, -0.5, 3.0, H)
    assert below["start_x_m"] == pytest.approx(0.5)
    assert below["end_height_m"] == pytest.approx(2.5)


def test_transition_widths_halve_from_8_to_1_64_diameters():
    widths = slip_surface.transition_widths_m(0.08)
    assert widths[0] == pytest.approx(0.64) and widths[-1] == pytest.approx(0.08 / 64)
    assert all(a == pytest.approx(2 * b_) for a, b_ in zip(widths, widths[1:]))


def test_fit_boundary_on_sharp_classes():
    rng = np.random.default_rng(4)
    x = rng.uniform(0.0, 4.0, 6000)
    z = rng.uniform(0.0, 8.0, 6000)
    moving = z > 0.3 + x * math.tan(math.radians(57.0))
    line = slip_surface.fit_boundary(x, z, moving, diameter_m=0.08)
    assert line["converged"]
    assert line["theta_deg"] == pytest.approx(57.0, abs=0.3)
    assert line["start_height_m"] == pytest.approx(0.3, abs=0.03)


# --- recovery of known surfaces ---------------------------------------------------------

RECOVERY = [
    # b, theta, start, ends_on
    (2.0, 55.0, 0.0, "stable_wall"),
    (2.0, 65.0, 0.0, "stable_wall"),
    (3.0, 60.0, 0.0, "stable_wall"),
    (3.0, 60.0, 1.0, "stable_wall"),
    (4.0, 55.0, 1.5, "stable_wall"),
    (5.0, 65.0, 0.0, "surface"),
    (8.0, 55.0, 0.0, "surface"),
    (8.0, 60.0, 0.0, "surface"),
    (8.0, 65.0, 0.8, "surface"),
]


@pytest.mark.parametrize("b, theta, start, ends_on", RECOVERY)
def test_recovers_block_boundary(b, theta, start, ends_on):
    result = extract(make_field(b, theta, start, seed=int(10 * b + theta)), b)
    assert result["found"], result["reason"]
    assert result["reason"] == "ok"
    assert abs(result["theta_deg"] - theta) < 0.5
    assert result["start_height_m"] == pytest.approx(start, abs=0.05)
    assert result["ends_on"] == ends_on
    expected = true_end(b, theta, start)
    assert result["end_height_m"] == pytest.approx(expected["end_height_m"], abs=0.15)
    assert result["end_x_m"] == pytest.approx(expected["end_x_m"], abs=0.1)
    quality = result["quality"]
    assert quality["accuracy"] > 0.98 and quality["contrast"] > 0.9
    assert quality["mean_moving_side"] > 1.0 > 0.2 > quality["mean_stationary_side"]
    # the reported uncertainty is small but covers the error of a sharp boundary
    assert 0.0 < result["theta_uncertainty_deg"] < 0.5


@pytest.mark.parametrize("theta", [60.0, 65.0])
def test_one_metre_fill_within_its_uncertainty(theta):
    """b = 1 m is 12 particles wide: the moving and stationary particles of a sharp
    boundary are separated by lines over about +-1 deg, so the error is compared with
    the reported uncertainty (and 1.5 deg) rather than with 0.5 deg."""
    for seed in range(3):
        result = extract(make_field(1.0, theta, 0.0, seed=seed), 1.0)
        assert result["found"], result["reason"]
        assert result["ends_on"] == "stable_wall"
        error = abs(result["theta_deg"] - theta)
        assert error < 1.5
        assert error < 3.0 * result["theta_uncertainty_deg"] + 0.1


def test_more_noise_and_bulk_rattlers():
    field = make_field(3.0, 60.0, 0.5, seed=5, noise=0.2, surface_rattlers=0.1, bulk_rattlers=0.02)
    result = extract(field, 3.0)
    assert result["found"], result["reason"]
    assert abs(result["theta_deg"] - 60.0) < 0.5
    assert result["start_height_m"] == pytest.approx(0.5, abs=0.05)
    assert result["counts"]["rattler"] > 0


def test_surface_band_holds_the_surface_rattlers():
    field = make_field(4.0, 60.0, seed=6, surface_rattlers=0.3)
    result = extract(field, 4.0)
    counts = result["counts"]
    assert counts["surface_band"] > 0
    assert abs(result["theta_deg"] - 60.0) < 0.5
    # all particles within 0.3 m of the top are in the 5-diameter (0.4 m) band
    z = field["position0"][:, 1] - CUSHION
    assert counts["surface_band"] >= np.count_nonzero(~field["fixed"] & (z > H - 0.3))


def test_fixed_cushion_particles_are_ignored():
    field = make_field(3.0, 60.0, seed=7)
    with_cushion = extract(field, 3.0)
    keep = ~field["fixed"]
    without = {k: (v[keep] if np.ndim(v) else v) for k, v in field.items()}
    without_cushion = extract(without, 3.0)
    assert with_cushion["counts"]["fixed"] == int(field["fixed"].sum()) > 0
    assert without_cushion["counts"]["fixed"] == 0
    assert with_cushion["theta_deg"] == without_cushion["theta_deg"]
    assert with_cushion["counts"]["used"] == without_cushion["counts"]["used"]
    # if the cushion were not ignored, it would be a moving region below the heel
    free = dict(field, fixed=np.zeros_like(field["fixed"]))
    spoiled = extract(free, 3.0, n_bootstrap=0)
    assert spoiled["counts"]["outside_fill"] > 0  # below the heel: outside the fill box
    assert spoiled["theta_deg"] == pytest.approx(with_cushion["theta_deg"], abs=1e-9)


def test_contacts_array_excludes_rattlers():
    field = make_field(3.0, 60.0, seed=8, surface_rattlers=0.0)
    rng = np.random.default_rng(0)
    n = len(field["radius"])
    loose = rng.choice(n, n // 20, replace=False)
    field["displacement"][loose] = rng.normal(0.0, 0.02, (len(loose), 2))  # cm-scale drift
    contacts = np.full(n, 4)
    contacts[loose] = 1
    result = extract(dict(field, contacts=contacts), 3.0)
    expected = int(np.count_nonzero(~field["fixed"][loose]))
    assert result["counts"]["low_contacts"] >= expected - result["counts"]["surface_band"]
    assert result["counts"]["low_contacts"] <= expected
    assert abs(result["theta_deg"] - 60.0) < 0.5
    assert extract(field, 3.0)["counts"]["low_contacts"] is None


def test_x_component():
    result = extract(make_field(4.0, 55.0, 0.5, seed=9), 4.0, component="x")
    assert result["found"] and result["component"] == "x"
    assert abs(result["theta_deg"] - 55.0) < 0.5


def test_diffuse_but_localised_band_is_found():
    result = extract(make_field(4.0, 60.0, kind="ramp", ramp_m=0.3, seed=10), 4.0)
    assert result["found"], result["reason"]
    assert abs(result["theta_deg"] - 60.0) < 0.5


# --- no surface -------------------------------------------------------------------------


@pytest.mark.parametrize("b", [1.0, 4.0, 8.0])
def test_gradient_in_x_is_not_a_surface(b):
    result = extract(make_field(b, kind="xgradient", seed=11), b)
    assert not result["found"]
    assert result["theta_deg"] is None and result["ends_on"] is None
    assert "admissible range" in result["reason"]
    assert result["checks"]["theta_range"] is False
    if b >= 4.0:
        assert result["checks"]["contrast"] is False


@pytest.mark.parametrize("b", [4.0, 8.0])
def test_smooth_gradient_across_the_line_is_not_a_surface(b):
    result = extract(make_field(b, 60.0, kind="ramp", ramp_m=3.0, seed=12), b)
    assert not result["found"]
    assert "contrast" in result["reason"]
    assert result["checks"] == {"converged": True, "theta_range": True, "accuracy": True, "contrast": False}
    assert result["fit"]["theta_deg"] == pytest.approx(60.0, abs=2.0)  # kept for diagnosis


def test_everything_moving():
    result = extract(make_field(4.0, kind="all", seed=13), 4.0)
    assert not result["found"] and result["reason"].startswith("everything moving")
    assert result["counts"]["stationary"] < 0.02 * result["counts"]["used"]


def test_nothing_moving():
    result = extract(make_field(4.0, kind="none", seed=14), 4.0)
    assert not result["found"] and result["reason"].startswith("nothing moving")


def test_random_classes_are_not_a_surface():
    field = make_field(4.0, seed=15)
    rng = np.random.default_rng(15)
    n = len(field["radius"])
    field["displacement"] = np.where(rng.random((n, 1)) < 0.5, [[-WALL, 0.0]], [[0.0, 0.0]]) + rng.normal(
        0.0, 0.1 * WALL, (n, 2)
    )
    result = extract(field, 4.0)
    assert not result["found"]
    assert result["checks"]["accuracy"] is False


def test_too_few_particles():
    field = make_field(4.0, seed=16)
    keep = np.arange(150)
    small = {k: (v[keep] if np.ndim(v) else v) for k, v in field.items()}
    result = extract(small, 4.0)
    assert not result["found"] and result["reason"].startswith("too few particles")
    json.dumps(result, allow_nan=False)


# --- uncertainty, determinism, output ----------------------------------------------------


def test_threshold_sensitivity_enters_the_uncertainty():
    """A transition widening upwards: each threshold reads a line of another angle.
    (The x-component, so that s = 0.5 lies on the synthetic line at every height.)"""
    b = 5.0
    fan = extract(make_field(b, 60.0, kind="fan", seed=17, noise=0.05), b, component="x")
    sharp = extract(make_field(b, 60.0, seed=17, noise=0.05), b, component="x")
    assert fan["found"], fan["reason"]
    spread = fan["uncertainty"]["theta_threshold_halfrange_deg"]
    by_threshold = fan["uncertainty"]["by_threshold"]
    assert set(by_threshold) == {"0.3", "0.4", "0.5", "0.6", "0.7"}
    thetas = [v["theta_deg"] for v in by_threshold.values()]
    assert spread == pytest.approx(0.5 * (max(thetas) - min(thetas)))
    assert spread > 1.0
    assert abs(fan["theta_deg"] - 60.0) < 0.5
    assert fan["theta_uncertainty_deg"] >= spread
    assert fan["theta_uncertainty_deg"] > 5 * sharp["theta_uncertainty_deg"]
    assert sharp["uncertainty"]["theta_threshold_halfrange_deg"] < 0.1


def test_deterministic_for_a_seed():
    field = make_field(3.0, 60.0, 0.5, seed=18)
    first = json.dumps(extract(field, 3.0, seed=3), sort_keys=True)
    second = json.dumps(extract(field, 3.0, seed=3), sort_keys=True)
    assert first == second
    again = make_field(3.0, 60.0, 0.5, seed=18)
    assert json.dumps(extract(again, 3.0, seed=3), sort_keys=True) == first


def _plain(value):
    if isinstance(value, dict):
        return all(isinstance(k, str) and _plain(v) for k, v in value.items())
    if isinstance(value, list):
        return all(_plain(v) for v in value)
    return value is None or type(value) in (bool, int, float, str)


def test_result_is_plain_json():
    result = extract(make_field(3.0, 60.0, seed=19), 3.0)
    text = json.dumps(result, allow_nan=False)
    assert _plain(json.loads(text)) and _plain(result)
    for key in (
        "found",
        "reason",
        "theta_deg",
        "theta_uncertainty_deg",
        "start_height_m",
        "end_height_m",
        "ends_on",
        "quality",
        "counts",
        "threshold",
        "method",
        "criterion",
        "uncertainty",
        "parameters",
    ):
        assert key in result
    counts = result["counts"]
    assert counts["used"] == counts["moving"] + counts["stationary"]
    assert counts["total"] == counts["used"] + counts["excluded"]
    assert counts["excluded"] == sum(
        counts[k] or 0 for k in ("fixed", "nonfinite", "outside_fill", "surface_band", "low_contacts", "rattler")
    )
    assert result["threshold"] == slip_surface.DEFAULT_THRESHOLD == 0.5


def test_no_bootstrap_and_no_sensitivity():
    result = extract(make_field(3.0, 60.0, seed=20), 3.0, n_bootstrap=0, threshold_sensitivity=())
    assert result["found"]
    assert result["theta_uncertainty_deg"] == 0.0
    assert result["uncertainty"]["n_bootstrap"] == 0


def test_load_field_round_trip(tmp_path):
    field = make_field(3.0, 60.0, seed=21)
    path = tmp_path / "field.npz"
    np.savez(path, **{k: (np.float64(v) if k == "wall_displacement" else v) for k, v in field.items()})
    loaded = slip_surface.load_field(path)
    assert isinstance(loaded["wall_displacement"], float)
    assert loaded["wall_displacement"] == WALL
    assert loaded["fixed"].dtype == bool
    assert extract(loaded, 3.0) == extract(field, 3.0)


def test_nonfinite_particles_are_excluded():
    field = make_field(3.0, 60.0, seed=22)
    free = np.flatnonzero(~field["fixed"])[:25]
    field["displacement"][free] = np.nan
    result = extract(field, 3.0)
    assert result["counts"]["nonfinite"] == 25
    assert abs(result["theta_deg"] - 60.0) < 0.5


# --- diffuse bands ---------------------------------------------------------------------------


def test_band_width_of_a_linear_ramp_is_half_the_ramp():
    rng = np.random.default_rng(3)
    distance = rng.uniform(-2.0, 2.0, 20000)
    s = np.clip(0.5 + distance / 1.2, 0.0, 1.0) + rng.normal(0.0, 0.05, distance.size)
    width, jump = slip_surface.band_width_m(distance, s, 0.1)
    assert width == pytest.approx(0.6, abs=0.06) and jump == pytest.approx(1.0, abs=0.05)


def test_a_wide_ramp_across_a_line_is_a_diffuse_band_not_a_surface():
    result = extract(make_field(8.0, 60.0, kind="ramp", ramp_m=3.0, seed=12), 8.0)
    assert not result["found"] and result["theta_deg"] is None
    assert result["classification"] == "diffuse band"
    band = result["diffuse_band"]
    assert band["theta_deg"] == pytest.approx(60.0, abs=1.5)
    assert band["band_width_m"] == pytest.approx(1.5, rel=0.25)
    assert band["contrast"] < 0.5 and band["theta_uncertainty_deg"] > 0


def test_a_gradient_wider_than_half_the_fill_is_not_a_band():
    result = extract(make_field(4.0, 60.0, kind="ramp", ramp_m=6.0, seed=12), 4.0)
    assert result["classification"] == "none" and result["diffuse_band"] is None
    assert "no band either" in result["reason"]


def test_a_sharp_surface_is_classified_as_one():
    result = extract(make_field(4.0, 60.0, seed=1), 4.0)
    assert result["found"] and result["classification"] == "surface" and result["diffuse_band"] is None
