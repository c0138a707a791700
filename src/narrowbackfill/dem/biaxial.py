"""The biaxial test's spec and the summary of its curve (calibration stage, engine side).

Importable in Debian's /usr/bin/python3 next to YADE (numpy only): workflow/yade/biaxial.py
validates its spec with ``BIAXIAL`` / ``validate_biaxial`` and summarises its curve with
``peak_state``, ``residual_state`` and ``curve_summary``. The table and the interpolation
of phi(mu_s) are in narrowbackfill.runs.calibration, so that editing them reruns no biaxial test.

Conventions (see workflow/yade/BIAXIAL.md): compression positive; sigma_1 is the axial
(vertical, strain-controlled) stress and sigma_3 the lateral (servo-controlled) one, both
per metre of thickness (force / (length x 1 m)), kPa; q = (sigma_1 - sigma_3) / 2,
p = (sigma_1 + sigma_3) / 2 (2-D Mohr circle: centre p, radius q), so a cohesionless
failure line through the origin has q / p = sin(phi).
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np

from narrowbackfill.dem import analysis as _analysis
from narrowbackfill.dem import spec as _spec

SpecError = _spec.SpecError

RESIDUAL_DEFINITION = (
    "mean of q/p (and of q and p) over the curve rows with axial strain in "
    "[residual_from_fraction x axial_strain_max, axial_strain_max]; phi_deg = asin(mean q/p)"
)
#: Width (axial strain) of the moving window the peak is read from: a single curve row
#: fluctuates by about 0.01 in q/p (stick-slip, some 0.6 deg), so the largest row alone is
#: biased high by the noise; the dense samples' peak is a plateau of about 0.5 % strain.
PEAK_WINDOW_STRAIN = 0.005
PEAK_DEFINITION = (
    "the largest centred moving mean of q and p over the loaded curve rows within a window of "
    "PEAK_WINDOW_STRAIN axial strain (an odd number of rows, at least one); q_over_p = mean q / "
    "mean p of that window, phi_deg = asin(q_over_p); raw_*: the single row with the largest q/p"
)
#: The fastest inertial number whose seed-mean peak phi lies within 0.5 deg of the peak at an
#: eight times slower rate, at mu_s 0.3 and 1.0 (three seeds, 20 kPa, the default sample;
#: benchmarks/bench_biaxial_rate.py, the table in workflow/yade/BIAXIAL.md). At 1.0 the peak
#: falls by 0.3-0.5 deg per halving above it.
CONVERGED_INERTIAL_NUMBER = 6.25e-5
INERTIAL_NUMBER_DEFINITION = (
    "I = strain_rate x d x sqrt(density / p), d = radius_min_m + radius_max_m (mean "
    "diameter), p = confining pressure (Pa), density = particle density (kg/m3)"
)


#: Keys of the biaxial spec (workflow/yade/biaxial.py). Ranges: see describe_range.
BIAXIAL = {
    "width_m": _spec.param(
        float,
        0.0,
        1000.0,
        lower_open=True,
        doc="target sample width after compression, m (paper 4.2); with "
        "height_m and porosity_guess it sets the number of discs",
    ),
    "height_m": _spec.param(
        float, 0.0, 1000.0, lower_open=True, doc="target sample height after compression, m (paper 8.4)"
    ),
    "radius_min_m": _spec.param(float, 0.0, 1.0, lower_open=True, doc="smallest disc radius, m"),
    "radius_max_m": _spec.param(float, 0.0, 1.0, lower_open=True, doc="largest disc radius, m"),
    "seed": _spec.param(int, 0, 20_000_000, doc="random seed of the particle cloud"),
    "mu_deposit": _spec.param(
        float,
        0.0,
        10.0,
        doc="grain-grain friction during the isotropic compression (as mu_deposit of the wall deposits)",
    ),
    "mu_s": _spec.param(float, 0.0, 10.0, doc="grain-grain friction during the axial loading"),
    "kn_particle_N_m": _spec.param(
        float, 0.0, 1e12, lower_open=True, doc="particle normal stiffness (material value), N/m"
    ),
    "ks_particle_N_m": _spec.param(
        float, 0.0, 1e12, lower_open=True, doc="particle shear stiffness (material value), N/m"
    ),
    "confining_kPa": _spec.param(
        float, 0.0, 1e5, lower_open=True, doc="isotropic compression stress and constant lateral stress, kPa"
    ),
    "axial_strain_max": _spec.param(
        float, 0.0, 0.5, lower_open=True, doc="axial (engineering) strain at the end of loading"
    ),
    "strain_rate_1_s": _spec.param(
        float,
        0.0,
        10.0,
        lower_open=True,
        default=None,
        doc="axial true strain rate, 1/s (give this or inertial_number)",
    ),
    "inertial_number": _spec.param(
        float,
        0.0,
        0.1,
        lower_open=True,
        default=None,
        doc="inertial number that sets the strain rate (give this or strain_rate_1_s); see INERTIAL_NUMBER_DEFINITION",
    ),
    **_spec.RUN_CONTROL,
    "output_points": _spec.param(
        int,
        2,
        100_000,
        doc="curve rows after the start row, at regular axial strain intervals axial_strain_max / output_points",
    ),
    "rolling_resistance": _spec.param(
        float,
        0.0,
        0.0,
        default=0.0,
        doc="rolling resistance coefficient; only 0 (none) is "
        "implemented (the Cundall-Strack contacts have no rolling law)",
    ),
    "density_kg_m3": _spec.param(
        float, 100.0, 20000.0, default=1900.0, doc="particle density, kg/m3 (no gravity: it sets the inertia only)"
    ),
    "porosity_guess": _spec.param(
        float,
        0.05,
        0.6,
        default=0.18,
        doc="porosity assumed to size the sample: N = width x height x (1 - porosity_guess) / (pi E[r^2])",
    ),
    "cloud_solid_fraction": _spec.param(
        float, 0.05, 0.6, default=0.35, doc="solid area fraction of the initial (loose) cloud"
    ),
    "compression_strain_rate_1_s": _spec.param(
        float,
        0.0,
        10.0,
        lower_open=True,
        default=0.1,
        doc="cap of the cell's strain rate during the "
        "isotropic compression, 1/s (limits the "
        "overshoot of the dynamic cell)",
    ),
    "stress_tolerance": _spec.param(
        float,
        0.0,
        0.5,
        lower_open=True,
        default=0.01,
        doc="compression / relaxation end: |sigma_ii / p - 1| <= this "
        "on both axes (and the unbalanced force criterion)",
    ),
    "residual_from_fraction": _spec.param(
        float, 0.0, 1.0, upper_open=True, default=0.8, doc="residual window starts at this fraction of axial_strain_max"
    ),
    "peak_hold_strain": _spec.param(
        float,
        0.0,
        0.5,
        upper_open=True,
        default=0.0,
        doc="the loading ends at the first curve row that lies this much axial strain beyond the "
        "end of the peak window of the rows so far (PEAK_DEFINITION), or at axial_strain_max; 0: always at "
        "axial_strain_max. A test that ends after its peak measures no residual (peak_passed)",
    ),
    "peak_drop": _spec.param(
        float,
        0.0,
        1.0,
        upper_open=True,
        default=0.0,
        doc="with peak_hold_strain: the loading ends only once the mean q/p of the newest peak "
        "window has also fallen this fraction below the peak's, so that a curve that only levels "
        "off (a plateau, whose largest window can come late) runs to axial_strain_max",
    ),
    "lateral_servo_damping": _spec.param(
        float,
        0.0,
        1.0,
        upper_open=True,
        default=0.5,
        doc="growDamping of the lateral stress servo (static cell) "
        "during loading: the share of the previous step's "
        "correction that is not applied again (YADE's default "
        "0.25 chatters at the strain-rate cap; BIAXIAL.md)",
    ),
    "lateral_servo_update_steps": _spec.param(
        int,
        1,
        1000,
        default=1,
        doc="steps between the servo's stress (and stiffness) "
        "updates from the contacts (globUpdate) during "
        "loading; in between it predicts the stress",
    ),
    "sigma_3_sample_steps": _spec.param(
        int,
        1,
        100_000,
        default=7,
        doc="steps between samples of the true lateral stress "
        "(Love formula) during loading, for its recorded "
        "deviation from confining_kPa; odd and prime, so that a "
        "servo oscillating with a period of a few steps is not "
        "sampled in one phase only (every 10 steps hid a 5 % "
        "swing of the update-every-5 servo as 1.5 %)",
    ),
    "sigma_3_tolerance": _spec.param(
        float,
        0.0,
        1.0,
        lower_open=True,
        default=0.01,
        doc="largest allowed relative deviation of a sample of sigma_3 "
        "from confining_kPa during loading; beyond it the test "
        "fails (exit 3): it would measure the servo, not the "
        "material",
    ),
}


#: Keys of a test that act only after the isotropic compression: the friction change, the
#: loading and the summary of its curve. The compression runs at mu_deposit whatever mu_s,
#: so every other key shapes a compressed sample that the tests of every mu_s share: one
#: sample per (confining pressure, seed) (workflow/yade/BIAXIAL.md, "Shared samples").
LOADING_KEYS = (
    "mu_s",
    "axial_strain_max",
    "strain_rate_1_s",
    "inertial_number",
    "output_points",
    "residual_from_fraction",
    "peak_hold_strain",
    "peak_drop",
    "lateral_servo_damping",
    "lateral_servo_update_steps",
    "sigma_3_sample_steps",
    "sigma_3_tolerance",
)
#: Keys of the spec of a compressed sample.
BIAXIAL_SAMPLE = {key: param for key, param in BIAXIAL.items() if key not in LOADING_KEYS}
#: Sample keys that change no result (a test may differ from its sample in them): none, since
#: the sync interval, the last such key, changes the trajectory in its last bits.
SAMPLE_KEYS_WITHOUT_EFFECT = ()


def _check_geometry(out: dict, name: str) -> None:
    r_min, r_max = out["radius_min_m"], out["radius_max_m"]
    if r_min > r_max:
        raise SpecError(
            f"{name} spec: key 'radius_min_m' = {r_min!r} exceeds radius_max_m = {r_max!r}; allowed (0, radius_max_m]"
        )
    for key in ("width_m", "height_m"):
        if out[key] < 10.0 * r_max:
            raise SpecError(
                f"{name} spec: key '{key}' = {out[key]!r} is below 10 "
                f"radius_max_m = {10 * r_max:g}; allowed [10 radius_max_m, 1000]"
            )
    n = particle_count(out)
    if n < 20:
        raise SpecError(
            f"{name} spec: keys 'width_m' = {out['width_m']!r}, 'height_m' = "
            f"{out['height_m']!r} give {n} discs; allowed at least 20"
        )


def validate_biaxial_sample(spec) -> dict:
    """Validated spec of a compressed sample (BIAXIAL_SAMPLE) or SpecError."""
    out = _spec.validate(spec, BIAXIAL_SAMPLE, "biaxial sample")
    _check_geometry(out, "biaxial sample")
    return out


def sample_spec(spec: Mapping) -> dict:
    """The sample part of a test spec (validated or not): the spec without the keys that act
    after the compression (LOADING_KEYS), i.e. the spec of the sample the test starts from."""
    return {key: value for key, value in spec.items() if key not in LOADING_KEYS}


def sample_mismatch(test_spec: Mapping, sample_spec_used: Mapping) -> str | None:
    """None when a compressed sample of spec sample_spec_used is the one a test of the
    validated test_spec starts from; otherwise the first differing key, as a sentence."""
    for key in BIAXIAL_SAMPLE:
        if key in SAMPLE_KEYS_WITHOUT_EFFECT:
            continue
        if sample_spec_used.get(key) != test_spec[key]:
            return f"key '{key}' is {sample_spec_used.get(key)!r} in the sample, {test_spec[key]!r} in the test"
    return None


def validate_biaxial(spec) -> dict:
    """Validated biaxial spec (defaults filled) or SpecError naming key, value and range."""
    out = _spec.validate(spec, BIAXIAL, "biaxial")
    _check_geometry(out, "biaxial")
    given = [k for k in ("strain_rate_1_s", "inertial_number") if out[k] is not None]
    if len(given) != 1:
        detail = (
            "neither is given"
            if not given
            else f"both are given (strain_rate_1_s = {out['strain_rate_1_s']!r}, "
            f"inertial_number = {out['inertial_number']!r})"
        )
        raise SpecError(
            f"biaxial spec: key 'strain_rate_1_s' or 'inertial_number': exactly "
            f"one must be given, {detail}; allowed strain_rate_1_s "
            f"{_spec.describe_range(BIAXIAL['strain_rate_1_s'])} or "
            f"inertial_number {_spec.describe_range(BIAXIAL['inertial_number'])}"
        )
    rows_in_window = out["output_points"] * (1.0 - out["residual_from_fraction"])
    if rows_in_window < 1.0 - 1e-9:
        raise SpecError(
            f"biaxial spec: key 'output_points' = {out['output_points']!r} "
            f"leaves no curve row in the residual window (residual_from_fraction "
            f"= {out['residual_from_fraction']!r}); allowed [ceil(1 / (1 - "
            f"residual_from_fraction)), 100000]"
        )
    return out


def particle_count(spec: Mapping) -> int:
    """Discs filling width x height at porosity_guess (radii uniform)."""
    return _analysis.layer_particle_count(
        spec["width_m"], spec["height_m"], spec["porosity_guess"], spec["radius_min_m"], spec["radius_max_m"]
    )


def strain_rate_of(spec: Mapping) -> float:
    """Axial true strain rate (1/s): strain_rate_1_s, or the one giving inertial_number."""
    if spec.get("strain_rate_1_s") is not None:
        return float(spec["strain_rate_1_s"])
    d = spec["radius_min_m"] + spec["radius_max_m"]
    return float(
        _analysis.rate_for_inertial_number(
            float(spec["inertial_number"]), d, spec["density_kg_m3"], spec["confining_kPa"]
        )
    )


def inertial_number(strain_rate_1_s, d_m, density_kg_m3, p_kPa) -> float:
    """I = strain_rate x d x sqrt(rho / p), p in kPa (dem.analysis.inertial_number_of_rate)."""
    return float(_analysis.inertial_number_of_rate(float(strain_rate_1_s), d_m, density_kg_m3, p_kPa))


# --- one test: peak and residual ------------------------------------------------------


def _curve_arrays(curve):
    if hasattr(curve, "to_dict") and hasattr(curve, "columns"):  # pandas DataFrame
        curve = {c: curve[c].to_numpy() for c in curve.columns}
    out = {}
    for key in ("axial_strain", "q_kPa", "p_kPa"):
        if key not in curve:
            raise ValueError(f"curve lacks the column '{key}'")
        out[key] = np.asarray(curve[key], dtype=float)
    if not (len(out["axial_strain"]) == len(out["q_kPa"]) == len(out["p_kPa"])):
        raise ValueError("curve columns differ in length")
    return out


def peak_window_rows(axial_strain, window_strain: float = PEAK_WINDOW_STRAIN) -> int:
    """Rows of the peak window: window_strain over the median row spacing, rounded, made odd."""
    spacing = np.diff(np.asarray(axial_strain, dtype=float))
    spacing = spacing[spacing > 0]
    if window_strain <= 0 or spacing.size == 0:
        return 1
    rows = max(1, int(round(window_strain / float(np.median(spacing)))))
    return rows if rows % 2 else rows + 1


def peak_state(curve, window_strain: float = PEAK_WINDOW_STRAIN) -> dict:
    """The peak of a curve (mapping or DataFrame with axial_strain, q_kPa, p_kPa) by
    PEAK_DEFINITION: over the rows after the start of loading (axial_strain > 0), the centred
    window of peak_window_rows rows with the largest mean q / mean p (window_strain = 0: the
    single largest row). A curve shorter than the window is one window."""
    c = _curve_arrays(curve)
    ratio = np.divide(c["q_kPa"], c["p_kPa"], out=np.full_like(c["q_kPa"], np.nan), where=c["p_kPa"] > 0)
    loaded = np.flatnonzero((c["axial_strain"] > 0) & np.isfinite(ratio))
    if loaded.size == 0:
        raise ValueError("curve has no loaded row (axial_strain > 0 with p > 0)")
    raw = int(loaded[np.argmax(ratio[loaded])])
    rows = min(peak_window_rows(c["axial_strain"][loaded], window_strain), loaded.size)
    kernel = np.ones(rows) / rows
    q_mean = np.convolve(c["q_kPa"][loaded], kernel, mode="valid")
    p_mean = np.convolve(c["p_kPa"][loaded], kernel, mode="valid")
    strain_mean = np.convolve(c["axial_strain"][loaded], kernel, mode="valid")
    best = int(np.argmax(q_mean / p_mean))
    qp = float(q_mean[best] / p_mean[best])
    return {
        "row": int(loaded[best + rows // 2]),
        "window_rows": rows,
        "axial_strain": float(strain_mean[best]),
        "q_kPa": float(q_mean[best]),
        "p_kPa": float(p_mean[best]),
        "q_over_p": qp,
        "phi_deg": math.degrees(math.asin(min(max(qp, -1.0), 1.0))),
        "raw_row": raw,
        "raw_axial_strain": float(c["axial_strain"][raw]),
        "raw_q_over_p": float(ratio[raw]),
        "raw_phi_deg": math.degrees(math.asin(min(max(float(ratio[raw]), -1.0), 1.0))),
        "definition": PEAK_DEFINITION,
    }


def _residual_rows(c: dict, axial_strain_max: float, from_fraction: float) -> np.ndarray:
    """Mask of the curve arrays' rows in the residual window (rows fall on whole time steps: a
    tolerance of 1e-3 x axial_strain_max admits rows one step short of a window edge)."""
    eps = 1e-3 * axial_strain_max
    strain = c["axial_strain"]
    return (strain >= from_fraction * axial_strain_max - eps) & (strain <= axial_strain_max + eps) & (c["p_kPa"] > 0)


def residual_state(curve, axial_strain_max: float, from_fraction: float = 0.8) -> dict:
    """Mean state over the rows with axial strain in [from_fraction, 1] x axial_strain_max
    (rows fall on whole time steps: a tolerance of 1e-3 x axial_strain_max admits rows
    that are one step short of a window edge)."""
    c = _curve_arrays(curve)
    lo, hi = from_fraction * axial_strain_max, axial_strain_max
    keep = _residual_rows(c, axial_strain_max, from_fraction)
    if not np.any(keep):
        raise ValueError(f"no curve row with axial strain in [{lo:g}, {hi:g}]")
    ratio = c["q_kPa"][keep] / c["p_kPa"][keep]
    qp = float(np.mean(ratio))
    return {
        "window_axial_strain": [lo, hi],
        "n_rows": int(np.count_nonzero(keep)),
        "q_over_p": qp,
        "q_over_p_std": float(np.std(ratio, ddof=1)) if ratio.size > 1 else float("nan"),
        "q_kPa": float(np.mean(c["q_kPa"][keep])),
        "p_kPa": float(np.mean(c["p_kPa"][keep])),
        "phi_deg": math.degrees(math.asin(min(max(qp, -1.0), 1.0))),
        "definition": RESIDUAL_DEFINITION,
    }


def peak_passed(curve, hold_strain: float, drop: float = 0.0) -> bool:
    """Whether a test's loading may end before axial_strain_max: hold_strain > 0, the newest
    curve row lies at least hold_strain of axial strain beyond the last row of the peak window
    (peak_state) of the rows so far, and the newest window's mean q / mean p lies at least the
    fraction drop below the peak's. The hold counts from the window's end, not its centre: on a
    rising curve the best window is the newest one, whose centre already lies half a window
    behind. The drop keeps a curve that only levels off running (its largest window can come
    late). The curve up to the last row is the one a longer test records, so the peak is the
    longer test's unless its curve rises above it again later (BIAXIAL.md, "Ending after the
    peak")."""
    if hold_strain <= 0:
        return False
    c = _curve_arrays(curve)
    strain = c["axial_strain"]
    if np.count_nonzero(strain > 0) < 2:
        return False
    peak = peak_state(curve)
    rows = peak["window_rows"]
    window_end = strain[min(peak["row"] + rows // 2, strain.size - 1)]
    # rows fall on whole time steps: a row one step short of the hold still counts
    if strain[-1] - window_end < hold_strain * (1.0 - 1e-3):
        return False
    newest = float(np.mean(c["q_kPa"][-rows:]) / np.mean(c["p_kPa"][-rows:]))
    return bool(newest <= (1.0 - drop) * peak["q_over_p"])


def residual_not_measured(axial_strain_max: float, from_fraction: float = 0.8) -> dict:
    """The residual record of a test whose loading ended after its peak, before the window."""
    return {
        "window_axial_strain": [from_fraction * axial_strain_max, axial_strain_max],
        "n_rows": 0,
        "q_over_p": None,
        "q_over_p_std": None,
        "q_kPa": None,
        "p_kPa": None,
        "phi_deg": None,
        "measured": False,
        "definition": RESIDUAL_DEFINITION + "; not measured: the loading ended after the peak (peak_hold_strain)",
    }


def curve_summary(curve, axial_strain_max: float, from_fraction: float = 0.8, ended_after_peak: bool = False) -> dict:
    """Peak and residual of a curve; a curve whose loading ended after its peak (peak_passed)
    short of the residual window has the residual residual_not_measured."""
    if ended_after_peak and not np.any(_residual_rows(_curve_arrays(curve), axial_strain_max, from_fraction)):
        residual = residual_not_measured(axial_strain_max, from_fraction)
    else:
        residual = residual_state(curve, axial_strain_max, from_fraction)
    return {"peak": peak_state(curve), "residual": residual}
