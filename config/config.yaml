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
  # frictionless then): it sets the density and the at-rest stress.
  material:
    gamma: 15.2
    radius_min: 0.03
    radius_max: 0.05
    kn_particle: 7.5e+7
    ks_particle: 6.25e+7
    kn_wall: 2.0e+9
    ks_wall: 2.0e+9
    mu_wall: 1.0
    mu_deposit: 0.5
  # Wall translation: zones of the wall stress profile, and where the wall stops, as a
  # fraction of H (paper: 0.1 % of H; plateau: far enough for the active plateau).
  loading:
    zones: 20
    stops:
      paper: 0.001
      plateau: 0.005
  # Seeds of the deposits (one deposit per width, seed and fidelity).
  seed: 1
  # Wall scenes: width b (m) and either the grain friction mu_s, or the friction angle phi
  # (deg), which the calibration turns into mu_s. Measured here: discs without rolling
  # resistance reach a peak phi of only about 19 deg at mu_s = 1.5 (the paper's 20-35 deg
  # cannot be reached; see README), so the figure scenes state mu_s and their phi comes
  # from the calibration.
  scenes:
    fig4_b1: {b: 1.0, mu_s: 1.5}
    b2_mu15: {b: 2.0, mu_s: 1.5}
    b3_mu15: {b: 3.0, mu_s: 1.5}
    b4_mu15: {b: 4.0, mu_s: 1.5}
    b6_mu15: {b: 6.0, mu_s: 1.5}
    b8_mu15: {b: 8.0, mu_s: 1.5}
    b3_mu03: {b: 3.0, mu_s: 0.3}
    b3_mu06: {b: 3.0, mu_s: 0.6}
  # The scenes the DEM figures are drawn from: Figure 2 (the model as built), Figure 4
  # (profile against theory, with the friction angle phi and the centrifuge tests'
  # interface angle delta of the theory curves, deg).
  figures:
    model_scene: fig4_b1
    profile_scene: fig4_b1
    profile_phi: 36.0
    profile_delta: 25.0
    # Figure 5 (widths at one phi) and Figure 6 (friction angles at one width).
    width_scenes: [b2_mu15, b3_mu15, b4_mu15, b6_mu15, b8_mu15]
    phi_scenes: [b3_mu03, b3_mu06, b3_mu15]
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
      biaxial: {width: 4.2, height: 8.4, inertial_number: 2.5e-4, axial_strain_max: 0.15, output_points: 150}
    default:
      geometry_scale: 1.0
      radius_scale: 1.5
      min_particles_across: 8
      n_layers: 9
      inertial_number: 1.5e-5
      damping: 0.7
      dt_safety: 0.8
      tolerance: 1.0e-3
      history_points: 100
      max_steps: 50000000
      biaxial: {width: 2.7, height: 5.4, inertial_number: 2.5e-4, axial_strain_max: 0.10, output_points: 100}
    smoke:
      geometry_scale: 0.25
      radius_scale: 0.8
      min_particles_across: 5
      n_layers: 3
      inertial_number: 1.0e-4
      damping: 0.7
      dt_safety: 0.8
      tolerance: 1.0e-2
      history_points: 50
      max_steps: 5000000
      biaxial: {width: 1.0, height: 2.0, inertial_number: 1.0e-3, axial_strain_max: 0.03, output_points: 30}

# Slip surfaces read off the DEM displacement fields (narrowbackfill.slip): a particle moves
# when the median of |u| / u_wall over its neighbours reaches threshold; the uncertainty
# combines a bootstrap of bootstrap refits with the spread over thresholds 0.3-0.7.
slip:
  threshold: 0.5
  bootstrap: 100
  seed: 0

# Calibration by biaxial tests (section 2.3): one test per mu_s, confining pressure (kPa)
# and seed; phi from the line through the origin in the q-p' plane. basis: which phi maps
# to mu_s (peak: the dense, small-strain strength; residual: large strain). check_mu_s:
# the mu_s of the paper's q/p' = 0.588 (Table 1).
calibration:
  basis: peak
  mu_s: [0.1, 0.3, 0.6, 1.0, 1.5]
  pressures: [10, 20, 40]
  seeds: [1]
  check_mu_s: 1.5
