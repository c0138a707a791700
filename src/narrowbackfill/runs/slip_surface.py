"""Slip surface of the narrow backfill read off a DEM displacement field (paper, section 3).

The paper reads the slip surface by eye as the boundary between the soil that moves with
the retaining wall and the soil that stays put, and finds a straight line rising from the
heel of the retaining wall at theta = 45 + phi/2 from the horizontal. This module does the
same automatically on ``field.npz`` of the translate stage.

Coordinates (as in field.npz): x in m from the retaining wall (x = 0) towards the stable
wall (x = b); y in m upwards from the bottom wall; the fill spans
cushion <= y <= cushion + H. Heights ``z`` in this module are measured upwards from the
heel of the retaining wall: z = y - cushion (m). Angles are in degrees at the interface,
measured from the horizontal, positive rising away from the retaining wall.

The model. In every case of the paper (narrow fill: a trapezoid block = upper rectangle +
wedge; wide fill: a fully developed wedge) the moving soil is exactly the part of the fill
*above* one straight line z = start + x tan(theta): for a narrow fill the whole upper
rectangle lies above the line, and for a wide fill nothing beyond the point where the line
reaches the surface does. The boundary is therefore fitted as a half-plane classifier.

The method, step by step (see METHOD for the one-paragraph summary):

1. Selection. Fixed particles (the cushion), particles outside the fill box, particles with
   a non-finite value, particles within ``surface_band_m`` of the local fill surface (where
   loose grains with few contacts drift) and, when the field has a ``contacts`` array,
   particles with fewer than ``min_contacts`` contacts are left out.
2. Normalised displacement s = |u| / wall displacement (``component="magnitude"``) or
   s = -u_x / wall displacement (``component="x"``, the component towards the wall).
3. Median filter: s is replaced by the median over each particle's ``median_neighbours``
   nearest neighbours (k-d tree). Isolated rattlers cannot change a median; a particle
   whose own s differs from its neighbourhood median by more than ``rattler_tolerance``
   (in wall displacements) is also counted as a rattler and left out of fit and scores.
4. Classes: moving if the filtered s >= threshold, stationary otherwise. (The median filter
   and the threshold commute, so the filter is computed once for all thresholds.)
5. Fit: a coarse-to-fine search over the line's angle (2 deg, then 0.1 deg) on a
   subsample, each angle with the offset that minimises the number of misclassified
   particles; then Newton fits of a logistic classifier
   P(moving) = 1 / (1 + exp(-d / w)), d = z cos(theta) - x sin(theta) - p the signed
   distance (m) from the line, positive above it, first on the filtered classes, then on
   each particle's own class with isolated strays (wrong side by more than ``trim_m``)
   left out. The transition width w is fitted as well (maximum likelihood over widths
   halving from 8 to 1/64 mean diameters, each fit started from the previous one): a sharp
   boundary gets a small w and the fit approaches the widest empty strip between the
   classes; a fixed wide w would let the acute corners of the two regions (at the heel
   and where the line meets the stable wall) tilt the line by several degrees in a narrow
   fill, and the median filter rounds off the same corners, which is why the final fit
   uses the unfiltered classes. The loss grows only linearly with the distance of a
   misclassified particle, so the strays that survive the trim have bounded influence.
6. Uncertainty: bootstrap over particles (Poisson weights, ``n_bootstrap`` refits) and the
   spread of theta over ``threshold_sensitivity``; they are combined in quadrature.
7. Decision (NO_SURFACE_CRITERION): a surface is reported only if enough particles are
   used, both classes are populated, the fitted angle is in the admissible range, the
   fitted line classifies most particles correctly and the displacement jumps across it
   within a few particle diameters.

Only numpy and scipy; no state, no I/O except ``load_field``.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
from scipy.spatial import cKDTree
from scipy.special import expit

# --- defaults -------------------------------------------------------------------------

DEFAULT_THRESHOLD = 0.5
"""Default moving/stationary threshold on the normalised displacement s = |u| / u_wall.

Justification. The soil of the sliding block follows the wall: its displacement towards
the wall is about one wall displacement, and its magnitude at least that (a wedge that
slides down a slip line at theta moves by about u_wall / cos(theta), about 2 u_wall at
60 deg). The stationary zone moves only elastically, a small fraction of u_wall. For the
x-component the two populations sit near 0 and 1, and 0.5 is the midpoint, the
minimum-error split for equal noise on both; for the magnitude it lies in the gap, closer
to the stationary level, which is where the paper draws its line (the edge of the zone of
"almost zero" displacement). The spread of theta over THRESHOLD_SENSITIVITY (0.3-0.7) is
part of the reported uncertainty, so a field whose answer depends on the threshold says so.
"""

THRESHOLD_SENSITIVITY = (0.3, 0.4, 0.5, 0.6, 0.7)
"""Thresholds refitted to measure the sensitivity of theta to the threshold."""

SURFACE_BAND_DIAMETERS = 5.0
"""Default depth of the excluded surface band, in mean particle diameters."""

MEDIAN_NEIGHBOURS = 9
"""Particles (the particle itself included) in the median filter's neighbourhood."""

RATTLER_TOLERANCE = 3.0
"""A particle whose normalised displacement differs from its neighbourhood median by more
than this many wall displacements is a rattler (left out). Larger than the jump across a
slip surface (about 1-2 for a sliding wedge), so no particle of a sharp boundary is lost."""

CONTRAST_HALFWIDTH_DIAMETERS = 4.0
"""The contrast compares the particles between 2 and 4 mean diameters on either side of
the fitted line (the outer half of a strip of this half-width, in diameters): a jump
of the displacement localised within a band up to about 4-8 diameters wide, the width of
a DEM shear band, shows in full."""

TRIM_DIAMETERS = 4.0
"""Default trim distance, in mean particle diameters: particles on the wrong side of the
line fitted to the filtered classes by more than max(trim, 4 fitted widths) are left out
of the final refit on the particles' own classes (isolated strays)."""

TRIM_WIDTHS = 4.0
ACTIVE_WIDTHS = 15.0

MIN_PARTICLES = 200
MIN_CLASS_FRACTION = 0.02
MIN_CLASS_COUNT = 30
MIN_ACCURACY = 0.9
MIN_CONTRAST = 0.5
THETA_RANGE_DEG = (5.0, 85.0)
# A fit that fails only the contrast criterion is a diffuse band when the displacement rises
# from 25 % to 75 % of its jump within this fraction of the fill width b across the line
# (wider: a gradient over the whole fill, not a band). Its profile is read over b, and at
# least this many mean diameters, either side of the line.
DIFFUSE_MAX_WIDTH_FRACTION = 0.5
BAND_PROFILE_DIAMETERS = 15.0
MIN_STRIP_COUNT = 10

NO_SURFACE_CRITERION = (
    "found = False, with the reason(s), unless all hold (defaults in brackets): "
    "(1) at least min_particles [200] particles are used after the exclusions; "
    "(2) each class holds at least max(min_class_count [30], min_class_fraction [2 %] of "
    "them) ('nothing moving' / 'everything moving' otherwise); "
    "(3) the fit converged and its inclination lies in theta_range_deg [5, 85] deg (a "
    "vertical boundary, e.g. a displacement decreasing with x alone, or one falling "
    "towards the stable wall is not a slip surface of this kind); "
    "(4) accuracy, the fraction of used particles whose own (unfiltered) class agrees "
    "with their side of the fitted line, is at least min_accuracy [0.9]; "
    "(5) contrast, the median normalised displacement of the particles 2-4 mean diameters "
    "above the line minus that of the particles 2-4 diameters below it "
    "(contrast_halfwidth_m = 4 diameters), is at least min_contrast [0.5]: the displacement "
    "jumps by at least half the wall displacement across a strip 4 diameters wide around "
    "the line. A linear gradient passes (5) only if it is steeper than 0.5 wall "
    "displacements per 0.75 contrast_halfwidth_m (0.33 u_wall per diameter), which "
    "at that scale is indistinguishable from a shear band."
)

METHOD = (
    "Fixed, out-of-box, non-finite and surface-band particles (and, if present, particles "
    "with too few contacts) excluded; normalised displacement s = |u|/u_wall (or -u_x/u_wall) "
    "median-filtered over the k nearest neighbours, outliers beyond rattler_tolerance "
    "dropped; moving if filtered s >= threshold; the boundary z = start + x tan(theta) "
    "(z above the heel) fitted as a half-plane classifier (moving above): coarse-to-fine "
    "angle search minimising misclassifications, then Newton fits of a logistic model "
    "(transition width fitted by maximum likelihood, continuation from 8 to 1/64 particle "
    "diameters), first on the filtered classes, then on the particles' own classes with "
    "strays beyond trim_m left out; uncertainty = bootstrap over particles "
    "(Poisson weights) and the spread over thresholds, combined in quadrature."
)

COMPONENTS = ("magnitude", "x")


# --- input ----------------------------------------------------------------------------


def load_field(path) -> dict:
    """Read field.npz of the translate stage into a dict of numpy arrays.

    ``wall_displacement`` (m) is returned as a Python float; every other entry as stored
    (``position0`` (N, 2) m, ``displacement`` (N, 2) m, ``radius`` (N,) m, ``fixed`` (N,)
    bool, ``layer`` (N,) int, optionally ``id`` and ``contacts``)."""
    with np.load(path, allow_pickle=False) as data:
        field = {name: np.array(data[name]) for name in data.files}
    if "wall_displacement" in field:
        field["wall_displacement"] = float(np.asarray(field["wall_displacement"]).reshape(()))
    return field


def normalised_displacement(displacement_m, wall_displacement_m: float, component: str = "magnitude") -> np.ndarray:
    """Particle displacement in units of the wall's displacement (dimensionless).

    ``component="magnitude"``: |u| / u_wall; ``component="x"``: -u_x / u_wall, the
    component towards the retaining wall (the wall moves in -x). ``displacement_m`` is
    (N, 2) in m; ``wall_displacement_m`` the magnitude of the wall's translation, m (> 0).
    """
    u = np.asarray(displacement_m, dtype=float)
    if u.ndim != 2 or u.shape[1] != 2:
        raise ValueError(f"displacement_m must have shape (N, 2), got {u.shape}")
    wall = float(wall_displacement_m)
    if not (math.isfinite(wall) and wall > 0):
        raise ValueError(f"wall_displacement_m = {wall_displacement_m!r} must be finite and > 0")
    if component == "magnitude":
        return np.hypot(u[:, 0], u[:, 1]) / wall
    if component == "x":
        return -u[:, 0] / wall
    raise ValueError(f"component = {component!r}; allowed {COMPONENTS}")


def classify_moving(
    displacement_m, wall_displacement_m: float, threshold: float = DEFAULT_THRESHOLD, component: str = "magnitude"
) -> np.ndarray:
    """Boolean array: True where a particle moves, i.e. s = |u| / u_wall >= threshold
    (or -u_x / u_wall >= threshold for ``component="x"``). See DEFAULT_THRESHOLD for the
    choice of 0.5. Displacements in m; non-finite values are classed stationary."""
    s = normalised_displacement(displacement_m, wall_displacement_m, component)
    with np.errstate(invalid="ignore"):
        return np.asarray(s >= float(threshold))


def knn_median(position_m, values, k: int = MEDIAN_NEIGHBOURS) -> np.ndarray:
    """Median of ``values`` over each point's k nearest neighbours (itself included).

    ``position_m`` (N, 2) in m. A median of k values ignores fewer than k/2 outliers, so
    isolated rattlers do not change their neighbours' class. Thresholding and this median
    commute: median(s) >= t exactly when a majority of the neighbours have s >= t."""
    pos = np.asarray(position_m, dtype=float)
    vals = np.asarray(values, dtype=float)
    n = len(vals)
    if n == 0:
        return vals.copy()
    k = int(max(1, min(k, n)))
    if k == 1:
        return vals.copy()
    _, idx = cKDTree(pos).query(pos, k=k)
    return np.median(vals[idx], axis=1)


def surface_depth_m(x_m, y_m, radius_m, b_m: float, bin_width_m: float) -> np.ndarray:
    """Depth (m) of each particle below the local top of the fill: the highest disc top
    (y + r) among the particles in its vertical column of width ``bin_width_m``."""
    x = np.asarray(x_m, dtype=float)
    y = np.asarray(y_m, dtype=float)
    top = y + np.asarray(radius_m, dtype=float)
    if len(x) == 0:
        return np.zeros(0)
    n_bins = max(1, int(math.ceil(b_m / bin_width_m)))
    column = np.clip((x / b_m * n_bins).astype(int), 0, n_bins - 1)
    highest = np.full(n_bins, -np.inf)
    np.maximum.at(highest, column, top)
    highest[~np.isfinite(highest)] = top.max()
    return highest[column] - y


# --- the boundary fit -----------------------------------------------------------------


def _dot(a, b) -> float:
    """Sum of a * b without BLAS (np.dot's thread start-up dominates for these sizes)."""
    return float(np.add.reduce(np.multiply(a, b), axis=None))


def _signed_distance(x, z, theta_rad, p):
    """Distance (m) from the line z cos(t) - x sin(t) = p, positive above it."""
    return z * math.cos(theta_rad) - x * math.sin(theta_rad) - p


def _best_offsets(x, z, sign, thetas_rad):
    """For each angle: offset p minimising misclassifications, and their number."""
    q = z[None, :] * np.cos(thetas_rad)[:, None] - x[None, :] * np.sin(thetas_rad)[:, None]
    order = np.argsort(q, axis=1, kind="stable")
    qs = np.take_along_axis(q, order, axis=1)
    moving = (sign[order] > 0).astype(np.int64)
    n = q.shape[1]
    # split after position j (j = -1 .. n-1): particles 0..j below (stationary side)
    moving_below = np.concatenate([np.zeros((len(thetas_rad), 1), np.int64), np.cumsum(moving, axis=1)], axis=1)
    stationary_above = (n - np.arange(n + 1))[None, :] - (moving_below[:, -1:] - moving_below)
    errors = moving_below + stationary_above
    best = np.argmin(errors, axis=1)
    lo = np.where(best > 0, qs[np.arange(len(best)), np.maximum(best - 1, 0)], qs[:, 0] - 1e-3)
    hi = np.where(best < n, qs[np.arange(len(best)), np.minimum(best, n - 1)], qs[:, -1] + 1e-3)
    return 0.5 * (lo + hi), errors[np.arange(len(best)), best]


def _initial_line(x, z, sign, rng, max_points=2000):
    """Coarse-to-fine search of (theta, p) minimising misclassifications on a subsample:
    2 deg steps over (0, 180) deg, then 0.1 deg steps around the best."""
    n = len(x)
    if n > max_points:
        pick = np.sort(rng.choice(n, size=max_points, replace=False))
        x, z, sign = x[pick], z[pick], sign[pick]
    coarse = np.radians(np.arange(1.0, 180.0, 2.0))
    _, err = _best_offsets(x, z, sign, coarse)
    best = np.flatnonzero(err == err.min())
    centre = float(np.degrees(coarse[best[len(best) // 2]]))
    fine = np.radians(centre + np.arange(-2.5, 2.5001, 0.1))
    fine = fine[(fine > 0) & (fine < math.pi)]
    p2, err2 = _best_offsets(x, z, sign, fine)
    # among equally good angles take the middle one
    best = np.flatnonzero(err2 == err2.min())
    j = int(best[len(best) // 2])
    return float(fine[j]), float(p2[j])


def _logistic_newton(x, z, sign, width, theta0, p0, weights=None, max_iter=50):
    """Weighted logistic fit of (theta, p): minimise sum w log(1 + exp(-sign d / width)),
    d = z cos(theta) - x sin(theta) - p. Damped Newton with backtracking; converged when
    the Newton decrement falls below 1e-10 of the loss (or 1e-12 absolute)."""
    if weights is None:
        weights = np.ones_like(x)

    def evaluate(theta, p, derivatives):
        c, s = math.cos(theta), math.sin(theta)
        d = z * c - x * s - p
        m = sign * d / width
        loss = float(_dot(weights, np.logaddexp(0.0, -m)))
        if not derivatives:
            return loss, None, None
        sig = expit(-m)
        dl_dd = -weights * sign * sig / width
        d2l_dd2 = weights * sig * (1.0 - sig) / width**2
        dd_dt = -z * s - x * c
        grad = np.array([_dot(dl_dd, dd_dt), -np.sum(dl_dd)])
        h_tt = _dot(d2l_dd2, dd_dt * dd_dt) - _dot(dl_dd, d + p)
        h_tp = -_dot(d2l_dd2, dd_dt)
        h_pp = np.sum(d2l_dd2)
        return loss, grad, np.array([[h_tt, h_tp], [h_tp, h_pp]])

    theta, p = float(theta0), float(p0)
    loss, grad, hess = evaluate(theta, p, True)
    for _ in range(max_iter):
        lam = 0.0
        scale = max(abs(hess[0, 0]), abs(hess[1, 1]), 1e-300)
        for _ in range(40):
            try:
                step = -np.linalg.solve(hess + lam * np.eye(2), grad)
                if np.all(np.isfinite(step)) and _dot(step, grad) <= 0:
                    break
            except np.linalg.LinAlgError:
                pass
            lam = max(lam * 10.0, 1e-6 * scale)
        decrement = -float(_dot(step, grad))
        if decrement <= max(1e-10 * loss, 1e-12):
            return theta, p, True
        # cap the angle step at 5 deg and the offset step at 20 widths
        factor = min(1.0, math.radians(5.0) / max(abs(step[0]), 1e-300), 20.0 * width / max(abs(step[1]), 1e-300))
        step = step * factor
        t = 1.0
        for _ in range(30):
            new_loss, _, _ = evaluate(theta + t * step[0], p + t * step[1], False)
            if new_loss <= loss - 1e-4 * t * factor * decrement:
                break
            t *= 0.5
        else:
            return theta, p, True  # no descent left at float precision
        theta, p = theta + t * step[0], p + t * step[1]
        loss, grad, hess = evaluate(theta, p, True)
    return theta, p, False


def _logistic_loss(x, z, sign, width, theta, p) -> float:
    """Negative log-likelihood of the logistic boundary model (see _logistic_newton)."""
    return float(np.sum(np.logaddexp(0.0, -sign * _signed_distance(x, z, theta, p) / width)))


def _fit_local(x, z, sign, width, theta, p, reach_m, weights=None, max_iter=50):
    """_logistic_newton on the particles that matter: within max(ACTIVE_WIDTHS widths,
    reach_m) of the line or on its wrong side (each other one changes the loss by less
    than exp(-15)). If the fitted line moved so far that a left-out particle would
    matter, the set is widened and the fit repeated (at most 3 times, then all)."""
    reach = max(ACTIVE_WIDTHS * width, reach_m)
    for attempt in range(4):
        d = sign * _signed_distance(x, z, theta, p)
        active = d < reach if attempt < 3 else np.ones(len(x), dtype=bool)
        w = None if weights is None else weights[active]
        new_theta, new_p, ok = _logistic_newton(
            x[active], z[active], sign[active], width, theta, p, weights=w, max_iter=max_iter
        )
        d_new = sign[~active] * _signed_distance(x[~active], z[~active], new_theta, new_p)
        if d_new.size == 0 or d_new.min() >= ACTIVE_WIDTHS * width:
            return new_theta, new_p, ok
        reach *= 2.0
    return new_theta, new_p, ok


def _fit_path(x, z, sign, theta, p, widths, reach_m):
    """Logistic fits of the line for decreasing transition widths, each started from the
    previous one (continuation); returns the maximum-likelihood (theta, p, width,
    converged)."""
    best = None
    for width in widths:
        theta, p, ok = _fit_local(x, z, sign, width, theta, p, reach_m)
        loss = _logistic_loss(x, z, sign, width, theta, p)
        if best is None or loss < best[0]:
            best = (loss, theta, p, width, ok)
    return best[1:]


def _robust_fit(x, z, moving_filtered, moving_raw, widths, trim_m, rng, passes=2):
    """The boundary fit of extract_slip_surface: (theta_rad, p, width_m, converged, keep).

    1. angle search, then logistic fits (continuation over ``widths``) on the
       median-filtered classes: robust to rattlers and scattered noise, but the filter
       rounds off the acute corners of the two regions at the walls, which tilts the line;
    2. the same fits on each particle's own class, leaving out particles on the wrong side
       of the previous line by more than max(trim_m, 4 widths) (isolated strays), twice.
    The width is fitted too (maximum likelihood over ``widths``): a fixed width wider
    than the real transition would let the acute corners of the regions tilt the line."""
    sign_f = np.where(moving_filtered, 1.0, -1.0)
    theta, p = _initial_line(x, z, sign_f, rng)
    theta, p, width, converged = _fit_path(x, z, sign_f, theta, p, widths, trim_m)
    sign = np.where(moving_raw, 1.0, -1.0)
    keep = np.ones(len(x), dtype=bool)
    for _ in range(passes):
        keep = sign * _signed_distance(x, z, theta, p) >= -max(trim_m, TRIM_WIDTHS * width)
        theta, p, width, converged = _fit_path(x[keep], z[keep], sign[keep], theta, p, widths, trim_m)
    return theta, p, width, converged, keep


def transition_widths_m(diameter_m: float, min_width_m: float | None = None, max_width_m: float | None = None) -> list:
    """Candidate logistic transition widths (m): halving from ``max_width_m`` (default 8
    mean diameters) down to ``min_width_m`` (default 1/64 diameter). The smallest width
    matters for a sharp boundary only: the fit then approaches the widest empty strip
    between the classes, and the width's own error (about min width / line length, in
    rad) stays far below the scatter of the particle positions."""
    lo = diameter_m / 64.0 if min_width_m is None else float(min_width_m)
    hi = 8.0 * diameter_m if max_width_m is None else float(max_width_m)
    widths = [hi]
    while widths[-1] / 2.0 >= lo * (1 - 1e-9):
        widths.append(widths[-1] / 2.0)
    return widths


def fit_boundary(
    x_m,
    z_m,
    moving,
    diameter_m: float,
    moving_filtered=None,
    trim_m: float | None = None,
    min_width_m: float | None = None,
    seed: int = 0,
) -> dict:
    """Fit the line z = start + x tan(theta) that best separates moving (above) from
    stationary (below) particles (the fit of extract_slip_surface, step 5).

    ``x_m`` (m) from the retaining wall, ``z_m`` (m) above the heel, ``moving`` bool (each
    particle's own class), ``moving_filtered`` bool (the median-filtered class; defaults
    to ``moving``), ``diameter_m`` the mean particle diameter (m) that sets the default
    lengths: ``trim_m`` (4 diameters) and ``min_width_m`` (1/64 diameter). Returns
    ``theta_deg`` (from the horizontal, in (0, 180): above 90 the line falls towards the
    stable wall), ``normal_offset_m`` p of z cos(theta) - x sin(theta) = p,
    ``start_height_m`` = p / cos(theta) (height at x = 0, None if vertical),
    ``transition_width_m`` (fitted), ``converged`` and ``n_trimmed``."""
    x = np.asarray(x_m, dtype=float)
    z = np.asarray(z_m, dtype=float)
    raw = np.asarray(moving, dtype=bool)
    filt = raw if moving_filtered is None else np.asarray(moving_filtered, dtype=bool)
    trim = TRIM_DIAMETERS * diameter_m if trim_m is None else float(trim_m)
    widths = transition_widths_m(diameter_m, min_width_m)
    theta, p, width, converged, keep = _robust_fit(x, z, filt, raw, widths, trim, np.random.default_rng(seed))
    out = _line_result(theta, p, converged)
    out["transition_width_m"] = float(width)
    out["n_trimmed"] = int(np.count_nonzero(~keep))
    return out


def _line_result(theta_rad, p, converged=True):
    c = math.cos(theta_rad)
    return {
        "theta_deg": math.degrees(theta_rad),
        "normal_offset_m": float(p),
        "start_height_m": float(p / c) if abs(c) > 1e-12 else None,
        "converged": bool(converged),
    }


def line_geometry(theta_deg: float, start_height_m: float, b_m: float, H_m: float) -> dict:
    """Where the line z = start + x tan(theta) (z above the heel, m) begins and ends in
    the fill 0 <= x <= b, 0 <= z <= H.

    ``start_x_m``: 0 if the line meets the retaining wall (start >= 0), else the x where it
    meets the base of the fill, -start / tan(theta). ``ends_on``: "stable_wall" if the
    line reaches x = b below the fill surface (``end_height_m`` = start + b tan(theta),
    ``end_x_m`` = b; narrow fill, trapezoid block), else "surface" (``end_height_m`` = H,
    ``end_x_m`` = (H - start) / tan(theta); fully developed wedge)."""
    tan_t = math.tan(math.radians(theta_deg))
    start_x = 0.0 if start_height_m >= 0 else -start_height_m / tan_t
    at_wall = start_height_m + b_m * tan_t
    if at_wall <= H_m:
        return {"start_x_m": start_x, "end_height_m": at_wall, "end_x_m": float(b_m), "ends_on": "stable_wall"}
    return {
        "start_x_m": start_x,
        "end_height_m": float(H_m),
        "end_x_m": (H_m - start_height_m) / tan_t,
        "ends_on": "surface",
    }


# --- selection ------------------------------------------------------------------------


def select_particles(
    field: Mapping,
    b_m: float,
    H_m: float,
    cushion_m: float,
    surface_band_m: float | None = None,
    min_contacts: int = 2,
    component: str = "magnitude",
    median_neighbours: int = MEDIAN_NEIGHBOURS,
    rattler_tolerance: float = RATTLER_TOLERANCE,
    wall_displacement_m: float | None = None,
) -> dict:
    """Particles used for the fit, their normalised and median-filtered displacement.

    Returns arrays over the used particles (``x_m``, ``z_m`` above the heel, ``s`` raw and
    ``s_filtered`` normalised displacement), ``index`` into the field, the mean particle
    diameter (m), the surface band used (m) and the counts of every exclusion."""
    pos = np.asarray(field["position0"], dtype=float)
    n = len(pos)
    wall = float(field["wall_displacement"] if wall_displacement_m is None else wall_displacement_m)
    s_all = normalised_displacement(field["displacement"], wall, component)
    radius = np.asarray(field["radius"], dtype=float) if "radius" in field else None
    fixed = np.asarray(field["fixed"], dtype=bool) if "fixed" in field else np.zeros(n, dtype=bool)
    x, y = pos[:, 0], pos[:, 1]
    z = y - cushion_m
    counts = {"total": int(n), "fixed": int(fixed.sum())}
    finite = np.isfinite(s_all) & np.isfinite(x) & np.isfinite(y)
    if radius is not None:
        finite &= np.isfinite(radius)
    free = ~fixed
    counts["nonfinite"] = int(np.count_nonzero(free & ~finite))
    keep = free & finite
    inside = (x >= 0) & (x <= b_m) & (z >= 0) & (z <= H_m + 0.05 * H_m)
    counts["outside_fill"] = int(np.count_nonzero(keep & ~inside))
    keep &= inside
    if radius is not None and np.any(keep):
        diameter = float(2.0 * np.mean(radius[keep]))
    elif np.any(keep):  # no radii: spacing of a dense packing
        diameter = float(math.sqrt(b_m * H_m / np.count_nonzero(keep)))
    else:
        diameter = float("nan")
    band = SURFACE_BAND_DIAMETERS * diameter if surface_band_m is None else float(surface_band_m)
    if np.any(keep) and band > 0:
        depth = np.full(n, np.inf)
        r = radius[keep] if radius is not None else np.full(np.count_nonzero(keep), diameter / 2)
        depth[keep] = surface_depth_m(x[keep], y[keep], r, b_m, max(4.0 * diameter, b_m / 400))
        near_surface = keep & (depth < band)
    else:
        near_surface = np.zeros(n, dtype=bool)
    counts["surface_band"] = int(near_surface.sum())
    keep &= ~near_surface
    if "contacts" in field:
        contacts = np.asarray(field["contacts"])
        low = keep & (contacts < min_contacts)
        counts["low_contacts"] = int(low.sum())
        keep &= ~low
    else:
        counts["low_contacts"] = None
    index = np.flatnonzero(keep)
    s = s_all[index]
    s_med = knn_median(pos[index], s, median_neighbours)
    outlier = np.abs(s - s_med) > rattler_tolerance
    counts["rattler"] = int(outlier.sum())
    good = ~outlier
    counts["used"] = int(good.sum())
    return {
        "index": index[good],
        "x_m": x[index][good],
        "z_m": z[index][good],
        "s": s[good],
        "s_filtered": s_med[good],
        "diameter_m": diameter,
        "surface_band_m": band,
        "counts": counts,
        "wall_displacement_m": wall,
    }


# --- scores ---------------------------------------------------------------------------


def boundary_scores(x_m, z_m, s, s_filtered, threshold, theta_deg, normal_offset_m, contrast_halfwidth_m) -> dict:
    """Quality of a fitted line (all dimensionless except the width, m).

    ``accuracy``: fraction of particles whose own class (s >= threshold) matches their
    side of the line; ``accuracy_filtered``: the same with the filtered class;
    ``contrast``: median s of the particles between contrast_halfwidth_m / 2 and
    contrast_halfwidth_m above the line minus the median of those at the same distances
    below it, the jump read just outside a strip of width contrast_halfwidth_m centred on
    the line (None if either side has fewer than MIN_STRIP_COUNT particles);
    ``mean_moving_side`` / ``mean_stationary_side``: mean s on either side and
    ``side_contrast`` their difference; ``strip_counts`` (below, above)."""
    d = _signed_distance(np.asarray(x_m), np.asarray(z_m), math.radians(theta_deg), normal_offset_m)
    above = d > 0
    raw = s >= threshold
    filt = s_filtered >= threshold
    inner, outer = 0.5 * contrast_halfwidth_m, contrast_halfwidth_m
    upper = (d > inner) & (d <= outer)
    lower = (d < -inner) & (d >= -outer)
    contrast = (
        float(np.median(s[upper]) - np.median(s[lower]))
        if upper.sum() >= MIN_STRIP_COUNT and lower.sum() >= MIN_STRIP_COUNT
        else None
    )
    mean_up = float(np.mean(s[above])) if above.any() else None
    mean_down = float(np.mean(s[~above])) if (~above).any() else None
    return {
        "accuracy": float(np.mean(raw == above)) if len(s) else None,
        "accuracy_filtered": float(np.mean(filt == above)) if len(s) else None,
        "contrast": contrast,
        "contrast_halfwidth_m": float(contrast_halfwidth_m),
        "mean_moving_side": mean_up,
        "mean_stationary_side": mean_down,
        "side_contrast": (mean_up - mean_down) if mean_up is not None and mean_down is not None else None,
        "strip_counts": [int(lower.sum()), int(upper.sum())],
    }


def band_width_m(distance_m, s, diameter_m: float, reach_m: float | None = None):
    """Width (m) across the line over which the median of s, binned by the signed distance
    from the line (one mean diameter per bin), rises from 25 % to 75 % of its jump between the
    two outermost occupied bins on either side; with the jump. (None, jump) when the profile
    has fewer than four occupied bins or rises by less than 0.2 wall displacements."""
    reach = max(reach_m or 0.0, BAND_PROFILE_DIAMETERS * diameter_m)
    edges = np.arange(-reach, reach + diameter_m, diameter_m)
    centres = 0.5 * (edges[1:] + edges[:-1])
    index = np.digitize(distance_m, edges) - 1
    medians = np.array(
        [
            np.median(s[index == k]) if np.count_nonzero(index == k) >= MIN_STRIP_COUNT // 2 else np.nan
            for k in range(len(centres))
        ]
    )
    occupied = np.isfinite(medians)
    if occupied.sum() < 4:
        return None, None
    centres, medians = centres[occupied], medians[occupied]
    low, high = float(np.mean(medians[:2])), float(np.mean(medians[-2:]))
    jump = high - low
    if jump < 0.2:
        return None, jump
    # A non-decreasing envelope (noise can make the binned profile dip) read at both levels.
    rising = np.maximum.accumulate(medians) + 1e-12 * np.arange(len(medians))
    quarter, three_quarters = np.interp([low + 0.25 * jump, low + 0.75 * jump], rising, centres)
    return float(three_quarters - quarter), jump


def _bootstrap(x, z, sign, width, theta, p, n_bootstrap, rng, reach_m):
    """(theta_deg, start_height_m) of n_bootstrap refits with Poisson(1) particle weights,
    each started from the fitted line (theta rad, p m) with its width (m)."""
    near = sign * _signed_distance(x, z, theta, p) < 2.0 * max(ACTIVE_WIDTHS * width, reach_m)
    x, z, sign = x[near], z[near], sign[near]
    out = []
    for _ in range(n_bootstrap):
        w = rng.poisson(1.0, size=len(x)).astype(float)
        t_b, p_b, _ = _fit_local(x, z, sign, width, theta, p, reach_m, weights=w, max_iter=30)
        c = math.cos(t_b)
        out.append((math.degrees(t_b), p_b / c if abs(c) > 1e-12 else float("nan")))
    return np.array(out).reshape(-1, 2)


def _as_float(value):
    if value is None:
        return None
    value = float(value)
    return value if math.isfinite(value) else None


# --- top level ------------------------------------------------------------------------


@dataclass(frozen=True)
class SlipSettings:
    """The tunables of the extraction (see extract_slip_surface). Lengths left None default to
    multiples of the mean particle diameter d: surface band 5 d, trim 4 d, contrast half-width
    4 d, smallest logistic transition width d / 64."""

    threshold: float = DEFAULT_THRESHOLD
    component: str = "magnitude"
    surface_band_m: float | None = None
    median_neighbours: int = MEDIAN_NEIGHBOURS
    rattler_tolerance: float = RATTLER_TOLERANCE
    min_contacts: int = 2
    min_transition_width_m: float | None = None
    contrast_halfwidth_m: float | None = None
    trim_m: float | None = None
    threshold_sensitivity: tuple = THRESHOLD_SENSITIVITY
    n_bootstrap: int = 100
    seed: int = 0
    min_particles: int = MIN_PARTICLES
    min_class_fraction: float = MIN_CLASS_FRACTION
    min_class_count: int = MIN_CLASS_COUNT
    min_accuracy: float = MIN_ACCURACY
    min_contrast: float = MIN_CONTRAST
    theta_range_deg: tuple = THETA_RANGE_DEG
    wall_displacement_m: float | None = None


def extract_slip_surface(
    field: Mapping, b_m: float, H_m: float, cushion_m: float, threshold: float = DEFAULT_THRESHOLD, **settings
) -> dict:
    """Slip surface of one DEM field as a JSON-serialisable dict.

    ``field``: mapping with ``position0`` (N, 2) m, ``displacement`` (N, 2) m, ``radius``
    (N,) m, ``fixed`` (N,) bool, ``wall_displacement`` m (overridden by
    ``wall_displacement_m``) and optionally ``contacts`` (N,) int. ``b_m``, ``H_m``,
    ``cushion_m``: fill width, fill height and cushion height (m, from meta.json). The other
    keyword arguments are the fields of SlipSettings.

    Keys: ``found`` (bool), ``reason`` ("ok" or why not), ``theta_deg``,
    ``theta_uncertainty_deg`` (bootstrap and threshold spread in quadrature; details in
    ``uncertainty``), ``start_height_m`` (height of the line above the heel at x = 0;
    negative: it starts on the base at ``start_x_m``), ``end_height_m`` and ``end_x_m``
    (where it ends), ``ends_on`` ("stable_wall" or "surface"), ``quality``, ``counts``,
    ``threshold``, ``component``, ``parameters``, ``criterion``, ``method`` and ``fit``
    (the fitted line even when not found, for diagnosis; None when no fit was made).
    Surface-related values are None when found is False. ``classification``: "surface",
    "diffuse band" (every criterion holds but the contrast, and the displacement rises from
    25 % to 75 % of its jump within DIFFUSE_MAX_WIDTH_FRACTION b: ``diffuse_band`` then holds
    its band_width_m, jump, contrast and the centre line's theta, uncertainty and ends,
    computed as for a surface) or "none"."""
    config = SlipSettings(threshold=float(threshold), **settings)
    sel = select_particles(
        field,
        b_m,
        H_m,
        cushion_m,
        config.surface_band_m,
        config.min_contacts,
        config.component,
        config.median_neighbours,
        config.rattler_tolerance,
        config.wall_displacement_m,
    )
    lengths = _derived_lengths(sel["diameter_m"], config)
    x, z, s, s_f = sel["x_m"], sel["z_m"], sel["s"], sel["s_filtered"]
    moving = s_f >= config.threshold
    counts = _selection_counts(sel["counts"], moving)
    result = _empty_result(sel, counts, lengths, config, b_m, H_m, cushion_m)

    refusal, need = _class_size_refusal(counts, config)
    if refusal:
        result["reason"] = refusal
        return result

    rng = np.random.default_rng(config.seed)
    raw = s >= config.threshold
    theta, p, width, converged, keep = _robust_fit(x, z, moving, raw, lengths["widths"], lengths["trim"], rng)
    counts["trimmed"] = int(np.count_nonzero(~keep))
    line = _line_result(theta, p, converged)
    line["transition_width_m"] = float(width)
    theta_deg = line["theta_deg"]
    scores = boundary_scores(x, z, s, s_f, config.threshold, theta_deg, p, lengths["halfwidth"])
    scores["transition_width_m"] = float(width)
    result["fit"] = line
    result["quality"] = scores

    failures = _criterion_failures(theta_deg, converged, scores, lengths["halfwidth"], config)
    result["checks"] = _criteria_held(failures)
    result["classification"] = "surface" if not failures else "none"
    diffuse = None
    if failures:
        result["reason"] = "; ".join(message for _, message in failures)
        if [name for name, _ in failures] != ["contrast"] or scores["contrast"] is None:
            return result
        diffuse, no_band = _diffuse_band(x, z, s, theta_deg, p, sel["diameter_m"], scores, b_m)
        if diffuse is None:
            result["reason"] += no_band
            return result

    sample = (x, z, s, s_f, raw, keep)
    surface = _surface_with_uncertainty(sample, line, width, theta, p, need, lengths, config, rng, b_m, H_m)
    if diffuse is not None:
        # Not a slip surface (found stays False); the centre line of the band, measured the same way.
        result["classification"] = "diffuse band"
        result["diffuse_band"] = {**diffuse, **surface}
        return result
    result.update({"found": True, "reason": "ok", **surface})
    return result


def _selection_counts(selected: Mapping, moving: np.ndarray) -> dict:
    """The particle counts of a selection with the moving and stationary classes added (trimmed:
    None until the robust fit has run)."""
    counts = dict(selected)
    counts["moving"] = int(moving.sum())
    counts["stationary"] = int((~moving).sum())
    counts["excluded"] = int(counts["total"] - counts["used"])
    counts["trimmed"] = None
    return counts


def _criteria_held(failures) -> dict:
    """Per criterion of a surface, whether it held (failures: (name, message) pairs)."""
    failed = {name for name, _ in failures}
    return {name: name not in failed for name in ("converged", "theta_range", "accuracy", "contrast")}


def _derived_lengths(diameter: float, config: SlipSettings) -> dict:
    """The fit's transition widths, the contrast half-width and the trim (m) of a mean diameter."""
    widths = transition_widths_m(diameter, config.min_transition_width_m) if math.isfinite(diameter) else []
    halfwidth = (
        float(config.contrast_halfwidth_m)
        if config.contrast_halfwidth_m is not None
        else CONTRAST_HALFWIDTH_DIAMETERS * diameter
    )
    trim = float(config.trim_m) if config.trim_m is not None else TRIM_DIAMETERS * diameter
    return {"widths": widths, "halfwidth": halfwidth, "trim": trim}


def _empty_result(sel, counts, lengths, config: SlipSettings, b_m, H_m, cushion_m) -> dict:
    """The result of a field without a surface, with every parameter the extraction used."""
    return {
        "found": False,
        "reason": None,
        "theta_deg": None,
        "theta_uncertainty_deg": None,
        "start_height_m": None,
        "start_x_m": None,
        "end_height_m": None,
        "end_x_m": None,
        "ends_on": None,
        "uncertainty": None,
        "quality": None,
        "checks": None,
        "classification": "none",
        "diffuse_band": None,
        "counts": counts,
        "threshold": config.threshold,
        "component": config.component,
        "fit": None,
        "method": METHOD,
        "criterion": NO_SURFACE_CRITERION,
        "parameters": {
            "b_m": float(b_m),
            "H_m": float(H_m),
            "cushion_m": float(cushion_m),
            "wall_displacement_m": _as_float(sel["wall_displacement_m"]),
            "mean_diameter_m": _as_float(sel["diameter_m"]),
            "surface_band_m": _as_float(sel["surface_band_m"]),
            "median_neighbours": int(config.median_neighbours),
            "rattler_tolerance": float(config.rattler_tolerance),
            "min_contacts": int(config.min_contacts),
            "transition_widths_m": [float(w) for w in lengths["widths"]],
            "contrast_halfwidth_m": _as_float(lengths["halfwidth"]),
            "trim_m": _as_float(lengths["trim"]),
            "threshold_sensitivity": [float(t) for t in config.threshold_sensitivity],
            "n_bootstrap": int(config.n_bootstrap),
            "seed": int(config.seed),
            "min_particles": int(config.min_particles),
            "min_class_fraction": float(config.min_class_fraction),
            "min_class_count": int(config.min_class_count),
            "min_accuracy": float(config.min_accuracy),
            "min_contrast": float(config.min_contrast),
            "theta_range_deg": [float(config.theta_range_deg[0]), float(config.theta_range_deg[1])],
        },
    }


def _class_size_refusal(counts: dict, config: SlipSettings) -> tuple[str | None, int]:
    """(why no boundary can be fitted, or None; the smallest class size a fit needs)."""
    n_used, threshold = counts["used"], config.threshold
    need = max(int(config.min_class_count), math.ceil(config.min_class_fraction * n_used))
    if n_used < config.min_particles:
        return f"too few particles: {n_used} used, at least {config.min_particles} needed", need
    if counts["moving"] < need:
        return (
            f"nothing moving: {counts['moving']} of {n_used} particles at s >= {threshold:g}, at least {need} needed"
        ), need
    if counts["stationary"] < need:
        return (
            f"everything moving: {counts['stationary']} of {n_used} "
            f"particles at s < {threshold:g}, at least {need} needed"
        ), need
    return None, need


def _criterion_failures(theta_deg, converged, scores, halfwidth, config: SlipSettings) -> list[tuple[str, str]]:
    """(criterion, message) of each criterion of a slip surface the fitted boundary fails."""
    lo, hi = config.theta_range_deg
    failures = []
    if not converged:
        failures.append(("converged", "the boundary fit did not converge"))
    if not lo <= theta_deg <= hi:
        failures.append(
            (
                "theta_range",
                f"fitted boundary inclination {theta_deg:.2f} deg outside the admissible range [{lo:g}, {hi:g}] deg",
            )
        )
    if scores["accuracy"] < config.min_accuracy:
        failures.append(
            (
                "accuracy",
                f"classification accuracy {scores['accuracy']:.3f} of the fitted line below {config.min_accuracy:g}",
            )
        )
    if scores["contrast"] is None:
        failures.append(
            (
                "contrast",
                f"fewer than {MIN_STRIP_COUNT} particles in a strip "
                f"{halfwidth / 2:.3g}-{halfwidth:.3g} m from the fitted "
                f"line on one side",
            )
        )
    elif scores["contrast"] < config.min_contrast:
        failures.append(
            (
                "contrast",
                f"near-boundary contrast {scores['contrast']:.3f} below "
                f"{config.min_contrast:g}: no localised jump in displacement "
                f"(smooth gradient)",
            )
        )
    return failures


def _diffuse_band(x, z, s, theta_deg, p, diameter, scores, b_m) -> tuple[dict | None, str]:
    """A boundary that fails only the contrast: ({band_width_m, jump, contrast}, "") when the
    displacement rises within DIFFUSE_MAX_WIDTH_FRACTION b of it, else (None, why not)."""
    distance = _signed_distance(x, z, math.radians(theta_deg), p)
    width_m, jump = band_width_m(distance, s, diameter, reach_m=b_m)
    if width_m is None or width_m > DIFFUSE_MAX_WIDTH_FRACTION * b_m:
        return None, (
            f"; no band either: the displacement rises by {jump if jump is not None else 0:.2f}"
            f" u_wall over {'an unmeasurable width' if width_m is None else f'{width_m:.2f} m'}"
            f" (a band needs at most {DIFFUSE_MAX_WIDTH_FRACTION:g} b = "
            f"{DIFFUSE_MAX_WIDTH_FRACTION * b_m:.2f} m)"
        )
    return {"band_width_m": width_m, "jump": jump, "contrast": scores["contrast"]}, ""


def _surface_with_uncertainty(sample, line, width, theta, p, need, lengths, config: SlipSettings, rng, b_m, H_m):
    """The fitted line's angle and ends with their uncertainty: a bootstrap over particles and the
    spread over the thresholds of threshold_sensitivity (in quadrature)."""
    x, z, s, s_f, raw, keep = sample
    sign = np.where(raw, 1.0, -1.0)
    boot = _bootstrap(x[keep], z[keep], sign[keep], width, theta, p, int(config.n_bootstrap), rng, lengths["trim"])
    by_threshold = {}
    for t in config.threshold_sensitivity:
        t = float(t)
        m_t = s_f >= t
        if m_t.sum() < need or (~m_t).sum() < need:
            by_threshold[f"{t:g}"] = None
            continue
        th_t, p_t, _, ok, _ = _robust_fit(x, z, m_t, s >= t, lengths["widths"], lengths["trim"], rng)
        by_threshold[f"{t:g}"] = _line_result(th_t, p_t, ok) if ok else None
    thetas_t = [v["theta_deg"] for v in by_threshold.values() if v is not None]
    starts_t = [v["start_height_m"] for v in by_threshold.values() if v is not None and v["start_height_m"] is not None]
    boot_std = float(np.std(boot[:, 0], ddof=1)) if len(boot) > 1 else 0.0
    boot_start_std = float(np.nanstd(boot[:, 1], ddof=1)) if len(boot) > 1 else 0.0
    spread = 0.5 * (max(thetas_t) - min(thetas_t)) if thetas_t else 0.0
    start_spread = 0.5 * (max(starts_t) - min(starts_t)) if starts_t else 0.0
    theta_deg, start = line["theta_deg"], line["start_height_m"]
    geometry = line_geometry(theta_deg, start, b_m, H_m)
    # end uncertainty: the bootstrap and threshold lines taken through the geometry
    ends_b = [line_geometry(t_b, c_b, b_m, H_m) for t_b, c_b in boot if math.isfinite(c_b)]
    ends_t = [
        line_geometry(v["theta_deg"], v["start_height_m"], b_m, H_m)
        for v in by_threshold.values()
        if v is not None and v["start_height_m"] is not None
    ]

    def end_uncertainty(key):
        std = float(np.std([e[key] for e in ends_b], ddof=1)) if len(ends_b) > 1 else 0.0
        values = [e[key] for e in ends_t]
        half = 0.5 * (max(values) - min(values)) if values else 0.0
        return math.hypot(std, half)

    return {
        "theta_deg": theta_deg,
        "theta_uncertainty_deg": math.hypot(boot_std, spread),
        "start_height_m": start,
        "start_x_m": geometry["start_x_m"],
        "end_height_m": geometry["end_height_m"],
        "end_x_m": geometry["end_x_m"],
        "ends_on": geometry["ends_on"],
        "uncertainty": {
            "theta_bootstrap_std_deg": boot_std,
            "theta_threshold_halfrange_deg": spread,
            "start_height_uncertainty_m": math.hypot(boot_start_std, start_spread),
            "end_height_uncertainty_m": end_uncertainty("end_height_m"),
            "end_x_uncertainty_m": end_uncertainty("end_x_m"),
            "n_bootstrap": int(len(boot)),
            "by_threshold": by_threshold,
        },
    }
