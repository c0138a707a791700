# The embedded default configuration of the workflow. Every key is documented in
# config/README.md with its unit, default and range; workflow/schemas/config.schema.yaml
# validates this file before any job starts.

analytic:
  # Points per wall profile (z from 0 to H).
  profile_points: 201
  # Section 5: laboratory cases compared with the method (Figures 9 and 10).
  cases:
    case1:
      figure: 9
      source: "Tsagareli [1]: translating rigid wall"
      H: 4.0
      b: 1.2
      gamma: 17.658
      phi: 37.0
      delta: 10.0
      q: 0.0
    case2:
      figure: 10
      source: "Fang and Ishibashi [36]: translating rigid wall"
      H: 1.0
      b: 1.02
      gamma: 15.4
      phi: 34.0
      delta: 17.0
      q: 0.0
  # Section 6: the basic parameters of the parameter study.
  study:
    H: 8.5
    b: 3.0
    gamma: 18.0
    phi: 30.0
    delta: 20.0
    q: 0.0
  # Figures 11-13: profiles while one parameter varies, the others as in study.
  sweeps:
    width: [1.0, 2.0, 3.0, 4.0, 5.0]
    phi: [24.0, 27.0, 30.0, 33.0, 35.0]
    delta: [6.0, 10.0, 15.0, 20.0]
  # Figure 14: h0/H against phi and against delta (from, to, points).
  location:
    phi: {from: 22.0, to: 38.0, points: 33}
    delta: {from: 6.0, to: 20.0, points: 29}
  # Table 2: the widths, the other parameters as in study.
  table2_widths: [2.0, 2.5, 3.0, 3.5, 4.0]

# The interpreter that imports YADE: Debian's python3 with the package yade (2023.02a). The
# workflow's own Python (the virtual environment) drives it as a subprocess.
yade_python: /usr/bin/python3

# The fidelity level of every DEM job (a key of dem.fidelities); switch it for the whole
# workflow with --config fidelity=NAME.
fidelity: default

# Discrete-element model of section 2 (YADE, 2-D discs of 1 m thickness).
dem:
  # Section 2.2: fill height above the cushion and the fixed cushion, m.
  geometry:
    H: 8.5
    cushion: 0.5
  # Table 1. Stiffnesses in N/m (combined in series at a contact, as in PFC); friction
  # as coefficients. mu_deposit is the grain friction while the layers settle (walls
  # frictionless then): it sets the density and the at-rest stress. 0, as the paper raises
  # the grain friction only after the last layer: dense (porosity about 0.16, like the
  # calibration's samples), at-rest K near 1 (not a soil's K0; no at-rest result is drawn).
  material:
    gamma: 15.2
    radius_min: 0.03
    radius_max: 0.05
    kn_particle: 7.5e+7
    ks_particle: 6.25e+7
    kn_wall: 2.0e+9
    ks_wall: 2.0e+9
    mu_wall: 1.0
    mu_deposit: 0.0
  # Wall translation: zones of the wall stress profile, and where the wall stops, as a
  # fraction of H (paper: 0.1 % of H; plateau: far enough for the active plateau). 0.4 % H:
  # in a build to 0.5 % H every run met the plateau criterion by 0.4 % H, and the force of
  # its last window at 0.4 % H was within 2.5 % of the one at 0.5 % H for b <= 5 m, 3-5 %
  # higher for b = 6-8 m (the seed scatter of E_h is about 6 %); 20 % less wall-run time.
  loading:
    zones: 20
    stops:
      paper: 0.001
      plateau: 0.004
  # Seeds of every wall scene (issue 15): a seed is a deposit, so every DEM result is a mean
  # over these packings with its scatter (one deposit per width, seed and fidelity). A fidelity
  # level may set its own (smoke: two).
  seeds: [1, 2, 3]
  # Wall scenes: width b (m) and either the grain friction mu_s, or the friction angle phi
  # (deg), which the calibration turns into mu_s. With the frictionless (dense) preparation
  # the calibrated discs reach the paper's 20-36 deg (README, "What the calibration found"),
  # so the scenes declare the paper's phi: Figure 4 at 36 deg, Figure 5 at 30 deg, Figure 6
  # at 20-35 deg.
  scenes:
    fig4_b1: {b: 1.0, phi: 36.0}
    b2_phi30: {b: 2.0, phi: 30.0}
    b3_phi30: {b: 3.0, phi: 30.0}
    b4_phi30: {b: 4.0, phi: 30.0}
    b5_phi30: {b: 5.0, phi: 30.0}
    b6_phi30: {b: 6.0, phi: 30.0}
    b7_phi30: {b: 7.0, phi: 30.0}
    b8_phi30: {b: 8.0, phi: 30.0}
    b3_phi20: {b: 3.0, phi: 20.0}
    b3_phi25: {b: 3.0, phi: 25.0}
    b3_phi35: {b: 3.0, phi: 35.0}
  # The scenes the DEM figures are drawn from: Figure 2 (the model as built), Figure 4
  # (profile against theory, with the friction angle phi and the centrifuge tests'
  # interface angle delta of the theory curves, deg).
  figures:
    model_scene: fig4_b1
    profile_scene: fig4_b1
    profile_phi: 36.0
    profile_delta: 25.0
    # Figure 5 (widths at one phi) and Figure 6 (friction angles at one width).
    width_scenes: [b2_phi30, b3_phi30, b4_phi30, b5_phi30, b6_phi30, b7_phi30, b8_phi30]
    phi_scenes: [b3_phi20, b3_phi25, b3_phi30, b3_phi35]
  # Named sets of numerical choices. geometry_scale scales H, the cushion and every b
  # (smoke only); radius_scale scales the radii of Table 1, capped so that at least
  # min_particles_across mean diameters fit across b; the wall moves at wall_speed (m/s)
  # or, when inertial_number is given instead, at the speed that gives it. biaxial: the
  # calibration's periodic sample (width, height in m, radii as the walls' without the
  # across-b cap), its strain rate (inertial number), end strain and curve points.
  fidelities:
    paper:
      geometry_scale: 1.0
      radius_scale: 1.0
      min_particles_across: 0
      n_layers: 9
      wall_speed: 1.0e-4
      damping: 0.7
      dt_safety: 0.8
      tolerance: 1.0e-3
      history_points: 200
      max_steps: 200000000
      biaxial: {width: 4.2, height: 8.4, inertial_number: 6.25e-5, axial_strain_max: 0.15, output_points: 150}
    default:
      geometry_scale: 1.0
      radius_scale: 1.5
      # The fidelity study at b = 2 m (README "Speed and accuracy"): 16.7 mean diameters across b
      # (the default's radii) agree with the paper's radii (25 across); 12.5 and 10 (radii x 2 and
      # 2.5) put h0/H 0.024-0.046 high and theta 4.6-5.1 deg steep. So every scene has at least 16:
      # b = 1 m (8 across before) at 0.78 x the paper's radii; b >= 2 m keeps 1.5 x.
      min_particles_across: 16
      n_layers: 9
      # From the fidelity study (README "Speed and accuracy"): at these radii I = 5e-5 gives the
      # results of 1.5e-5 (the former default) within their seed scatter at 0.3 x the wall run's steps.
      inertial_number: 5.0e-5
      damping: 0.7
      dt_safety: 0.8
      tolerance: 1.0e-3
      # Every width deposited on its own: fills cut from the widest deposit cost 0.28 x the deposits
      # they replace, but over the nine scenes of b = 2-7 m their K0 is lower (0.93 against
      # 0.95-0.98), their wall friction at the paper's stop 1.6 deg higher, and E_h at it 3.5 % lower,
      # with no verdict within the figures' resolution at three seeds (README "Levers of the
      # ensemble build").
      deposit_cut: false
      # The layers before the last two settle to 1e-2 only (the last two bring the whole column
      # to 1e-3), from clouds of solid fraction 0.5 (0.35: a longer fall): at b = 3 m about half
      # the deposition steps for the same porosity (0.165).
      layer_tolerance: 1.0e-2
      cloud_solid_fraction: 0.5
      # No shear springs while the deposition is frictionless (they carry no force there); the
      # wall run restores them on every contact. dt 1.45 x; 0.685 x a b = 2 m deposit's
      # particle-steps (100 seeds), 0.709 x the default build's deposition; at b = 2 m over 100
      # fresh pairs every quantity agrees with the springs kept, at both stops (docs/levers.md,
      # "ks0, a second fresh sample"). Needs mu_deposit = 0.
      deposition_shear_stiffness: zero
      # The wall runs re-create the frictionless deposit's discs in strips 4 r_max wide before
      # friction is set (the same contacts, summed in another order): 1.30 x the moving phase's
      # rate at b = 8 m, 1.04-1.09 x at 2 m; every quantity agrees with the as-deposited order at
      # both stops (docs/levers.md, "The wall runs' discs in strips"). Needs mu_deposit = 0.
      wall_run_body_order: strips
      # The deposition re-creates its frictionless discs in strips 4 r_max wide at the start of
      # every phase after the first: the same steps to settle (1.004 x at b = 2 m, 100 pairs;
      # 0.98 x at 8 m), a faster step in the wide fills (1.24-1.25 x on b = 8 m pairs); every
      # quantity agrees with the deposit's order at b = 2 m over 100 pairs, none differs at 8 m
      # over 4 (docs/levers.md, "The deposition's discs in strips"). Needs mu_deposit = 0.
      deposition_body_order: strips
      history_points: 100
      max_steps: 50000000
      # The calibration's rate: the fastest whose seed-mean peak lies within 0.5 deg of an eight times
      # slower test's (workflow/yade/BIAXIAL.md, "Rate"); the peaks lie at 0.5-2.4 % of axial strain
      # (0 and 0.1: plateaus, largest late). A test ends 2 % of strain past its peak once q/p has
      # fallen 10 % below it (BIAXIAL.md "Economy": no peak of 42 full-length tests changed, 0.82 x
      # their cost); a plateau runs to 5 %.
      biaxial: {width: 2.7, height: 5.4, inertial_number: 6.25e-5, axial_strain_max: 0.05, output_points: 50,
                peak_hold_strain: 0.02, peak_drop: 0.1}
    smoke:
      geometry_scale: 0.25
      radius_scale: 0.8
      min_particles_across: 5
      n_layers: 3
      # Two seeds: enough for the ensemble statistics to be exercised, not for their numbers. The
      # narrower fills of a seed are cut from its widest deposit (b = 1 m has smaller particles).
      seeds: [1, 2]
      deposit_cut: true
      inertial_number: 1.0e-4
      damping: 0.7
      dt_safety: 0.8
      tolerance: 1.0e-2
      history_points: 50
      max_steps: 5000000
      # At I = 1e-3 (16 times the default's rate) the servo lags the dilation by up to 1.5 % of sigma_3.
      biaxial: {width: 1.0, height: 2.0, inertial_number: 1.0e-3, axial_strain_max: 0.03, output_points: 30,
                sigma_3_tolerance: 0.02, seeds: [1], peak_hold_strain: 0.01, peak_drop: 0.1}

# Slip surfaces read off the DEM displacement fields (narrowbackfill.runs.slip_surface): a particle moves
# when the median of |u| / u_wall over its neighbours reaches threshold; the uncertainty
# combines a bootstrap of bootstrap refits with the spread over thresholds 0.3-0.7.
slip:
  threshold: 0.5
  bootstrap: 100
  seed: 0

# Calibration by biaxial tests (section 2.3): one test per mu_s, confining pressure (kPa)
# and seed; phi from the line through the origin in the q-p' plane, per seed, then the seed
# mean. basis: which phi maps to mu_s (peak: the dense, small-strain strength; residual: large
# strain). check_mu_s: the mu_s of the paper's q/p' = 0.588 (Table 1).
calibration:
  basis: peak
  # 0.1 reaches about 15 deg, below the scenes' lowest 20; 3.0 about 38 deg (Figure 4 declares
  # 36; at mu_s = 10 the discs reach about 40 deg, BIAXIAL.md). Not 0 (issue 15, BIAXIAL.md
  # "Economy"): the frictionless tests (6.5 deg) were 17.5 % of the tests' particle-steps and
  # only bend the interpolant below mu_s 0.3: phi = 20 deg takes mu_s 0.213 instead of 0.208
  # (+0.17 deg, 0.31 standard errors, by the full table), every other scene's mu_s unchanged.
  mu_s: [0.1, 0.3, 0.6, 1.0, 1.5, 3.0]
  # The mean stress of the sliding wedge at the active state (about 30-90 kPa at H = 8.5 m);
  # the peak phi rises with the pressure of the isotropic compression (denser samples: 1-2 deg
  # from 20 to 80 kPa, BIAXIAL.md "Pressure"), so the calibration spans the fill's range
  # rather than the paper's 10-40 kPa. Not 20 kPa (issue 15, BIAXIAL.md "Economy"): the fit
  # through the origin weighs a pressure by p^2 (20 kPa: 1/21 of the weight) while its tests
  # took 45 % of the loading steps; without it the table moved by at most 0.05 deg (0.09
  # standard errors) at 0.54 x the cost.
  pressures: [40, 80]
  seeds: [1, 2, 3]
  check_mu_s: 1.5

# Issue 7: the DEM's speed/accuracy trade. One reference scene run at a set of fidelity
# points (each a base level of dem.fidelities with overrides, run as fidelity study-<point>)
# and seeds; errors against reference_point (mean over its seeds), judged against the
# seed-to-seed scatter of both (the standard error of the difference of the two means).
# Outside the default build: `make study` builds it and puts it in the report
# (include_in_report). The reference scene states mu_s (each study point is a fidelity
# without a calibration of its own): 0.5 gives about 27 deg by the calibration of issue 14 (30
# deg, the paper's Figure 5 angle, by the one before, whose servo inflated the peak). rankine_phi: the friction angle (deg) of the Rankine
# normalisation of the profile error; null takes the calibration's phi at the scene's mu_s.
fidelity_study:
  include_in_report: false
  reference_scene: {b: 2.0, mu_s: 0.5}
  seeds: [1, 2, 3]
  stops: [plateau]
  rankine_phi: null
  # The reference: the paper's radii, layers, tolerance, damping and time step at I = 1.5e-5
  # (the paper's 1e-4 m/s, I about 7e-7 here, costs about 20 times more; a run at I = 5e-6,
  # r10i05, costs 2.5 times r10's wall run). One-at-a-time variations around the default and the
  # reference; points with one seed check a choice (their noise floor is wider and the
  # recommendation ignores them).
  reference_point: r10
  points:
    r10: {base: paper, overrides: {inertial_number: 1.5e-5, history_points: 100, max_steps: 100000000}}
    r10i05: {base: paper, seeds: [1], overrides: {inertial_number: 5.0e-6, history_points: 100, max_steps: 100000000}}
    r10i50: {base: paper, overrides: {inertial_number: 5.0e-5, history_points: 100, max_steps: 100000000}}
    default: {base: default, overrides: {}}
    # (the cap of 8 diameters across that these points were measured with keeps their radii)
    r20: {base: default, overrides: {radius_scale: 2.0, min_particles_across: 8}}
    r25: {base: default, overrides: {radius_scale: 2.5, min_particles_across: 8}}
    i05: {base: default, seeds: [1], overrides: {inertial_number: 5.0e-6}}
    i15: {base: default, overrides: {inertial_number: 1.5e-5}}
    i15e4: {base: default, seeds: [1], overrides: {inertial_number: 1.5e-4}}
    # The paper's wall speed (I about 1e-6 here) at the default's radii: one seed, about 2e9 particle-steps.
    v1e4: {base: default, seeds: [1], overrides: {wall_speed: 1.0e-4}}
    tol1e2: {base: default, overrides: {tolerance: 1.0e-2}}
    layers5: {base: default, seeds: [3], overrides: {n_layers: 5}}
    damp03: {base: default, overrides: {damping: 0.3}}
    dt05: {base: default, seeds: [1], overrides: {dt_safety: 0.5}}
    layertol1e3: {base: default, seeds: [1], overrides: {layer_tolerance: 1.0e-3}}
    # Levers of the deposition alone (issue 27; damp03 and tol1e2 above change the wall runs too).
    # The deposits with shear springs, as before the default adopted ks = 0 while frictionless
    # (docs/levers.md, "Deposition levers"; in the deposition's strips, adopted after it); the
    # two damping and tolerance points below are not adopted.
    springs: {base: default, overrides: {deposition_shear_stiffness: configured}}
    # The wall runs' discs in the deposit's order, as before the default adopted the strips
    # (shares the deposits of `default`; docs/levers.md).
    unsorted: {base: default, overrides: {wall_run_body_order: as_deposited}}
    # The deposition's discs in the order they fell, as before the default adopted its strips.
    depunsorted: {base: default, overrides: {deposition_body_order: as_deposited}}
    depdamp03: {base: default, overrides: {deposition_damping: 0.3}}
    deptol1e2: {base: default, overrides: {deposition_tolerance: 1.0e-2}}
