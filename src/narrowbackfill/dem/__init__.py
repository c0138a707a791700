"""Pure helpers of the DEM stages (deposit, translate) run by workflow/yade/*.py.

These modules run in two interpreters: Debian's /usr/bin/python3 next to YADE (numpy 1.24,
no scipy or pandas) and the project's venv (numpy 2). They import only the standard
library and numpy. Units: m, kPa, kN/m and degrees at the interface, radians inside.

- spec:     validation of the deposit and translate spec JSON (ranges, unknown keys).
- analysis: zone binning of wall forces, plateau detection, inertial number, porosity and
            unit weight of a disc packing.
- runtime:  progress/ETA formatting and atomic file writing.
- biaxial:  the biaxial test's spec, its curve summary (peak, residual) and the sigma_3 record;
            a change reruns the calibration, not the wall scenes (narrowbackfill.plan.sources).
"""
