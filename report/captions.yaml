fig03:
  title: "Figure 3. Biaxial calibration"
  caption: >-
    Periodic 2-D biaxial tests at fidelity "{{ config.fidelity }}" with the wall scenes' particles and contact model,
    prepared with grain friction {{ config.dem.material.mu_deposit }}, sigma_3 held by the lateral servo (its largest
    deviation is in the methods' list of differences): q against axial strain at mu_s =
    {{ config.calibration.check_mu_s }} for {{ config.calibration.pressures | join(', ') }} kPa (the first seed); the
    peak states of every seed with the line q/p' = sin(phi) of the seed-mean fit and its standard error (dashed: the
    paper's 0.588); phi against mu_s for the grid {{ config.calibration.mu_s | join(', ') }}, the mean over
    n = {{ config.calibration.seeds | length }} seed(s) with bars of one standard error of that mean, peak (a moving mean
    over 0.5 % of axial strain) and residual (mean over the last 20 % of the strain; not measured, and not drawn,
    when the tests end after their peak, the biaxial key peak_hold_strain). Scenes that declare phi take
    mu_s from the {{ config.calibration.basis }} curve.
fig02:
  title: "Figure 2. The DEM model as built"
  caption: >-
    Scene {{ config.dem.figures.model_scene }} at fidelity "{{ config.fidelity }}", its first seed ({{ seeds[0] }}): discs at the start of loading coloured
    by deposition layer ({{ config.dem.fidelities[config.fidelity].n_layers }} layers), the fixed cushion in grey, the
    retaining wall (red, translating to the left) with its {{ config.dem.loading.zones }} measurement zones, and the
    stable wall. Radii {{ config.dem.material.radius_min }}-{{ config.dem.material.radius_max }} m times the fidelity's
    radius scale.
fig04:
  title: "Figure 4. Normalised lateral stress against normalised depth: DEM and theory"
  caption: >-
    Scene {{ config.dem.figures.profile_scene }} (b = {{ config.dem.scenes[config.dem.figures.profile_scene].b }} m) at
    fidelity "{{ config.fidelity }}": the DEM stress on the retaining wall after relaxation, at the paper's stop and at
    the plateau stop, as the mean over n = {{ seeds | length }} seeds (deposits) with a band of one standard error of
    that mean, neighbouring measurement zones merged until each holds at least 10 contacts on average (a zone of
    H / {{ config.dem.loading.zones }} holds two or three at the default radii, and its stress is the noise of a
    force chain or two); the arching solution (equation 6) and the presented approach with phi =
    {{ config.dem.figures.profile_phi }} deg and delta = {{ config.dem.figures.profile_delta }} deg (the centrifuge
    tests' interface), and the presented approach with the wall friction the DEM mobilised (its seed mean). gamma is the
    first seed's measured unit weight. {{ measured_note }}
# Figure captions of the HTML report: Jinja templates rendered with the configuration
# (config), the figure's case parameters (case) and the study parameters (study).
fig07:
  title: "Figure 7. A horizontal layer between two rigid walls, and the Mohr circle beside the wall"
  caption: >-
    Drawn for the study case (H = {{ study.H }} m, b = {{ study.b }} m, gamma = {{ study.gamma }} kN/m3, phi =
    {{ study.phi }} deg, delta = {{ study.delta }} deg, q = {{ study.q }} kPa) from the computed solution: (a) the
    layer at mid-depth of the upper rectangle with the stresses of equation 4 (thickness exaggerated, width to
    scale); (b) the limit Mohr circle through the wall point (sigma_x, sigma_x tan delta), whose sigma_x / sigma_z
    reproduces K of equation 5. Analytical, no DEM involved.
fig08:
  title: "Figure 8. The trapezoid block and a thin layer of its triangle"
  caption: >-
    Drawn for the study case (H = {{ study.H }} m, b = {{ study.b }} m, gamma = {{ study.gamma }} kN/m3, phi =
    {{ study.phi }} deg, delta = {{ study.delta }} deg, q = {{ study.q }} kPa): (a) the block ABCD to scale, the
    slip plane BD at theta = 45 + phi/2, the rectangle AECD and the triangle EBD, the lateral stress of the
    presented approach on the retaining wall and its resultant E_h at h0 above the heel; (b) the layer at mid-depth
    of the triangle with the stresses its equilibrium carries (equations 11-13; the stresses drawn balance to
    round-off, a test checks it). Analytical, no DEM involved.
fig09:
  title: "Figure 9. Case 1: the method against the classic theories"
  caption: >-
    Lateral earth pressure on a translating rigid wall, {{ case.source }}: H = {{ case.H }} m,
    b = {{ case.b }} m, gamma = {{ case.gamma }} kN/m3, phi = {{ case.phi }} deg,
    delta = {{ case.delta }} deg, q = {{ case.q }} kPa. Analytical, no DEM involved.
    {{ measured_note }}
fig10:
  title: "Figure 10. Case 2: the method against the classic theories"
  caption: >-
    Lateral earth pressure on a translating rigid wall, {{ case.source }}: H = {{ case.H }} m,
    b = {{ case.b }} m, gamma = {{ case.gamma }} kN/m3, phi = {{ case.phi }} deg,
    delta = {{ case.delta }} deg, q = {{ case.q }} kPa. Analytical, no DEM involved.
    {{ measured_note }}
fig11:
  title: "Figure 11. Effect of the backfill width b"
  caption: >-
    Profiles of the presented approach for b = {{ config.analytic.sweeps.width | join(', ') }} m;
    H = {{ study.H }} m, gamma = {{ study.gamma }} kN/m3, phi = {{ study.phi }} deg,
    delta = {{ study.delta }} deg, q = {{ study.q }} kPa.
fig12:
  title: "Figure 12. Effect of the soil friction angle phi"
  caption: >-
    Profiles of the presented approach for phi = {{ config.analytic.sweeps.phi | join(', ') }} deg;
    H = {{ study.H }} m, b = {{ study.b }} m, gamma = {{ study.gamma }} kN/m3,
    delta = {{ study.delta }} deg, q = {{ study.q }} kPa.
fig13:
  title: "Figure 13. Effect of the wall friction angle delta"
  caption: >-
    Profiles of the presented approach for delta = {{ config.analytic.sweeps.delta | join(', ') }} deg;
    H = {{ study.H }} m, b = {{ study.b }} m, gamma = {{ study.gamma }} kN/m3,
    phi = {{ study.phi }} deg, q = {{ study.q }} kPa.
fig14:
  title: "Figure 14. Height of the resultant h0/H against phi and delta"
  caption: >-
    Left: phi from {{ config.analytic.location.phi.from }} to {{ config.analytic.location.phi.to }} deg
    at delta = {{ study.delta }} deg; right: delta from {{ config.analytic.location.delta.from }} to
    {{ config.analytic.location.delta.to }} deg at phi = {{ study.phi }} deg; H = {{ study.H }} m,
    b = {{ study.b }} m, gamma = {{ study.gamma }} kN/m3. Squares: the end points the paper states.
figS1:
  title: "Figure S1. DEM: retaining-wall force against wall displacement"
  caption: >-
    From at rest to the active state at fidelity "{{ config.fidelity }}", the first seed ({{ seeds[0] }}) of every scene
    (dashed: the run that stops at {{ config.dem.loading.stops.paper * 100 }} % of H; solid: the run to
    {{ config.dem.loading.stops.plateau * 100 }} % of H); circles: the force after the wall stopped and the fill
    relaxed, for each of the n = {{ seeds | length }} seeds. Scenes: {% for name, scene in config.dem.scenes.items() %}{{ name }} (b = {{ scene.b }} m,
    {% if scene.phi is defined %}phi = {{ scene.phi }} deg{% else %}mu_s = {{ scene.mu_s }}{% endif %}){{ ", " if not loop.last }}{% endfor %}. Beyond the paper.
fig05:
  title: "Figure 5. Slip surfaces for several widths, wall at the paper's stop"
  caption: >-
    Displacement magnitude over the wall's at the start-of-loading positions (grey: fixed cushion), fidelity
    "{{ config.fidelity }}", wall stopped at {{ config.dem.loading.stops.paper * 100 }} % of H and relaxed. Lines:
    the slip surface fitted by narrowbackfill.runs.slip (threshold {{ config.slip.threshold }} of the wall displacement);
    dashed: the centre line of a diffuse band (no localised jump in displacement, but the rise from 25 % to 75 % of it within half the fill width); where the field shows neither the panel says so and no line is drawn. Scenes:
    {% for name in config.dem.figures.width_scenes %}{{ name }} (b = {{ config.dem.scenes[name].b }} m{% if config.dem.scenes[name].phi is defined %}, phi = {{ config.dem.scenes[name].phi }} deg{% else %}, mu_s = {{ config.dem.scenes[name].mu_s }}{% endif %}){{ ", " if not loop.last }}{% endfor %}. Panels: the first seed ({{ seeds[0] }}) of each scene. The last panel: the seed ensemble of every scene of the figure at this stop (mean over the seeds with a surface or a band, one standard error of that mean; the label k/n: how many of the n = {{ seeds | length }} seeds showed one), against b, with 45 + phi/2 at the scenes' calibrated phi.

fig05b:
  title: "Figure 5b. Slip surfaces for several widths, wall at the plateau stop"
  caption: >-
    Displacement magnitude over the wall's at the start-of-loading positions (grey: fixed cushion), fidelity
    "{{ config.fidelity }}", wall stopped at {{ config.dem.loading.stops.plateau * 100 }} % of H and relaxed. Lines:
    the slip surface fitted by narrowbackfill.runs.slip (threshold {{ config.slip.threshold }} of the wall displacement);
    dashed: the centre line of a diffuse band (no localised jump in displacement, but the rise from 25 % to 75 % of it within half the fill width); where the field shows neither the panel says so and no line is drawn. Scenes:
    {% for name in config.dem.figures.width_scenes %}{{ name }} (b = {{ config.dem.scenes[name].b }} m{% if config.dem.scenes[name].phi is defined %}, phi = {{ config.dem.scenes[name].phi }} deg{% else %}, mu_s = {{ config.dem.scenes[name].mu_s }}{% endif %}){{ ", " if not loop.last }}{% endfor %}. Panels: the first seed ({{ seeds[0] }}) of each scene. The last panel: the seed ensemble of every scene of the figure at this stop (mean over the seeds with a surface or a band, one standard error of that mean; the label k/n: how many of the n = {{ seeds | length }} seeds showed one), against b, with 45 + phi/2 at the scenes' calibrated phi.

fig06:
  title: "Figure 6. Slip surfaces for several friction angles, wall at the paper's stop"
  caption: >-
    Displacement magnitude over the wall's at the start-of-loading positions (grey: fixed cushion), fidelity
    "{{ config.fidelity }}", wall stopped at {{ config.dem.loading.stops.paper * 100 }} % of H and relaxed. Lines:
    the slip surface fitted by narrowbackfill.runs.slip (threshold {{ config.slip.threshold }} of the wall displacement);
    dashed: the centre line of a diffuse band (no localised jump in displacement, but the rise from 25 % to 75 % of it within half the fill width); where the field shows neither the panel says so and no line is drawn. Scenes:
    {% for name in config.dem.figures.phi_scenes %}{{ name }} (b = {{ config.dem.scenes[name].b }} m{% if config.dem.scenes[name].phi is defined %}, phi = {{ config.dem.scenes[name].phi }} deg{% else %}, mu_s = {{ config.dem.scenes[name].mu_s }}{% endif %}){{ ", " if not loop.last }}{% endfor %}. Panels: the first seed ({{ seeds[0] }}) of each scene. The last panel: the seed ensemble of every scene of the figure at this stop (mean over the seeds with a surface or a band, one standard error of that mean; the label k/n: how many of the n = {{ seeds | length }} seeds showed one), against the calibrated phi, with 45 + phi/2.

fig06b:
  title: "Figure 6b. Slip surfaces for several friction angles, wall at the plateau stop"
  caption: >-
    Displacement magnitude over the wall's at the start-of-loading positions (grey: fixed cushion), fidelity
    "{{ config.fidelity }}", wall stopped at {{ config.dem.loading.stops.plateau * 100 }} % of H and relaxed. Lines:
    the slip surface fitted by narrowbackfill.runs.slip (threshold {{ config.slip.threshold }} of the wall displacement);
    dashed: the centre line of a diffuse band (no localised jump in displacement, but the rise from 25 % to 75 % of it within half the fill width); where the field shows neither the panel says so and no line is drawn. Scenes:
    {% for name in config.dem.figures.phi_scenes %}{{ name }} (b = {{ config.dem.scenes[name].b }} m{% if config.dem.scenes[name].phi is defined %}, phi = {{ config.dem.scenes[name].phi }} deg{% else %}, mu_s = {{ config.dem.scenes[name].mu_s }}{% endif %}){{ ", " if not loop.last }}{% endfor %}. Panels: the first seed ({{ seeds[0] }}) of each scene. The last panel: the seed ensemble of every scene of the figure at this stop (mean over the seeds with a surface or a band, one standard error of that mean; the label k/n: how many of the n = {{ seeds | length }} seeds showed one), against the calibrated phi, with 45 + phi/2.

figS2:
  title: "Figure S2. DEM wall stress for every width against the presented approach and Coulomb"
  caption: >-
    Relaxed DEM stress on the retaining wall at fidelity "{{ config.fidelity }}" (circles: paper's stop; squares: plateau
    stop) for the scenes of Figure 5, the mean over n = {{ seeds | length }} seeds with bars of one standard error of
    that mean, over merged zones of at least 10 contacts on average (as Figure 4), with the presented approach and Coulomb at the measured unit weight (seed mean), the scene's calibrated
    phi and the wall friction angle mobilised in the DEM (seed mean, capped at phi). Beyond the paper.
