# Values published by Yang & Deng (2019) and the tolerances the workflow checks them to.
# These are the only numbers typed in by hand; the checks rule recomputes each
# "reproduced" value from the parameters given here, independent of config.yaml.
#
# A check: name, quantity (h0_over_H, E_h, K, min_width_rankine, min_width_coulomb), the
# method and parameters it is computed with (a list broadcasts; reduce: mean averages),
# the published value, the tolerance (absolute), strict (a failed strict check fails the
# regression target), and where in the paper the value stands.

table2:
  widths: [2.0, 2.5, 3.0, 3.5, 4.0]
  parameters: {H: 8.5, gamma: 18.0, phi: 30.0, delta: 20.0}
  rows:
    coulomb: [0.33, 0.33, 0.33, 0.33, 0.33]
    experiment: [0.43, 0.42, 0.43, 0.41, 0.41]
    presented_approach: [0.391, 0.380, 0.392, 0.371, 0.372]
  averages:
    coulomb: 0.33
    experiment: 0.42
    presented_approach: 0.381

checks:
  - name: "Table 2: h0/H, average over b = 2.0-4.0 m"
    quantity: h0_over_H
    method: paper
    parameters: {H: 8.5, b: [2.0, 2.5, 3.0, 3.5, 4.0], gamma: 18.0, phi: 30.0, delta: 20.0}
    reduce: mean
    published: 0.381
    tolerance: 0.001
    strict: true
    source: "Table 2, presented approach, average"
  - {name: "Table 2: h0/H at b = 2.0 m", quantity: h0_over_H, method: paper,
     parameters: {H: 8.5, b: 2.0, gamma: 18.0, phi: 30.0, delta: 20.0},
     published: 0.391, tolerance: 0.012, strict: true, source: "Table 2, presented approach"}
  - {name: "Table 2: h0/H at b = 2.5 m", quantity: h0_over_H, method: paper,
     parameters: {H: 8.5, b: 2.5, gamma: 18.0, phi: 30.0, delta: 20.0},
     published: 0.380, tolerance: 0.012, strict: true, source: "Table 2, presented approach"}
  - {name: "Table 2: h0/H at b = 3.0 m", quantity: h0_over_H, method: paper,
     parameters: {H: 8.5, b: 3.0, gamma: 18.0, phi: 30.0, delta: 20.0},
     published: 0.392, tolerance: 0.012, strict: true, source: "Table 2, presented approach"}
  - {name: "Table 2: h0/H at b = 3.5 m", quantity: h0_over_H, method: paper,
     parameters: {H: 8.5, b: 3.5, gamma: 18.0, phi: 30.0, delta: 20.0},
     published: 0.371, tolerance: 0.012, strict: true, source: "Table 2, presented approach"}
  - {name: "Table 2: h0/H at b = 4.0 m", quantity: h0_over_H, method: paper,
     parameters: {H: 8.5, b: 4.0, gamma: 18.0, phi: 30.0, delta: 20.0},
     published: 0.372, tolerance: 0.012, strict: true, source: "Table 2, presented approach"}
  - {name: "Table 2: Coulomb h0/H", quantity: h0_over_H, method: coulomb,
     parameters: {H: 8.5, b: 3.0, gamma: 18.0, phi: 30.0, delta: 20.0},
     published: 0.33, tolerance: 0.005, strict: false, source: "Table 2, Coulomb theory"}
  - {name: "Figure 14: h0/H at phi = 22 deg", quantity: h0_over_H, method: paper,
     parameters: {H: 8.5, b: 3.0, gamma: 18.0, phi: 22.0, delta: 20.0},
     published: 0.408, tolerance: 0.001, strict: true, source: "Section 6, Figure 14"}
  - {name: "Figure 14: h0/H at phi = 38 deg", quantity: h0_over_H, method: paper,
     parameters: {H: 8.5, b: 3.0, gamma: 18.0, phi: 38.0, delta: 20.0},
     published: 0.368, tolerance: 0.001, strict: true, source: "Section 6, Figure 14"}
  - {name: "Figure 14: h0/H at delta = 6 deg", quantity: h0_over_H, method: paper,
     parameters: {H: 8.5, b: 3.0, gamma: 18.0, phi: 30.0, delta: 6.0},
     published: 0.344, tolerance: 0.001, strict: true, source: "Section 6, Figure 14"}
  - {name: "Figure 14: h0/H at delta = 20 deg", quantity: h0_over_H, method: paper,
     parameters: {H: 8.5, b: 3.0, gamma: 18.0, phi: 30.0, delta: 20.0},
     published: 0.380, tolerance: 0.001, strict: true, source: "Section 6, Figure 14"}
  - name: "Rankine limit: h0/H of the method at delta = 0"
    quantity: h0_over_H
    method: paper
    parameters: {H: 8.5, b: [1.0, 3.0, 8.0], gamma: 18.0, phi: [20.0, 30.0, 40.0], delta: 0.0}
    reduce: max_deviation
    published: 0.3333333333333333
    tolerance: 1.0e-12
    strict: true
    source: "Equation 5 reduces to Rankine at delta = 0 (paper/README.md)"
  - name: "Rankine limit: E_h of the method at delta = 0 over Ka gamma H^2 / 2"
    quantity: E_h_over_rankine
    method: paper
    parameters: {H: 8.5, b: [1.0, 3.0, 8.0], gamma: 18.0, phi: [20.0, 30.0, 40.0], delta: 0.0}
    reduce: max_deviation
    published: 1.0
    tolerance: 1.0e-12
    strict: true
    source: "Equation 5 reduces to Rankine at delta = 0 (paper/README.md)"
  - {name: "Section 3: minimum width for a full Rankine wedge (m)", quantity: min_width_rankine,
     parameters: {H: 8.5, phi: 30.0}, published: 5.0, tolerance: 0.1, strict: false,
     source: "Section 3 (the paper rounds H / tan 60 deg)"}
  - {name: "Section 3: minimum width for a full Coulomb wedge (m)", quantity: min_width_coulomb,
     parameters: {H: 8.5, phi: 30.0, delta: 20.0}, published: 5.889, tolerance: 0.02,
     strict: false, source: "Section 3 (the wall friction behind this value is not stated)"}

# Published values and claims the DEM stages are compared with (reported, not strict: the DEM of
# this project is a different code, 2-D discs at other fidelities).
#
# The decision rule, fixed before the runs (src/narrowbackfill/runs/decision.py): a DEM check
# "agrees" when the 90 % interval of its estimate lies inside claim +- margin (two one-sided
# tests), "differs" when the 95 % interval lies beyond the margin, and is "undecided" otherwise;
# only "agrees" passes. Each margin is what the figures resolve and what a design engineer would
# notice, about 5 % of a design force or moment:
# - E_h_ratio 0.05: the DEM's E_h within 5 % of the method's. 5 % is what the fidelity study's
#   figures resolve (study.statistics.FIGURES_FRAC) and less than the spread of the classic
#   theories at these widths (Rankine to Coulomb is about 10 %).
# - h0_over_H 0.02: a shift of 0.02 H moves the overturning moment by 0.02 / 0.38, about 5 %,
#   the same share as the force's margin (Table 2 prints h0/H to 0.01).
# - theta_deg 3.0: the slip-surface figures resolve a few degrees (the band's half-width at the
#   default radii); 3 deg moves the wedge's top width by about 10 % at theta = 60 deg.
# - theta_width_change_deg 3.0: "independent of b" means theta changes by less than the angle's
#   own margin over the widths of Figure 5.
# - q_over_p 0.02: 0.02 in sin(phi) is 1.4 deg of phi at 36 deg, about 5 % in K_a.
# Directional claims (E_h rises with b; h0/H above 1/3) are decided by their one-sided bound with
# margin 0: the paper states a direction, not a size. The report counts the checks and also gives
# each one's Holm-corrected verdict over the family of DEM checks.
dem_checks:
  margins: {E_h_ratio: 0.05, h0_over_H: 0.02, theta_deg: 3.0, theta_width_change_deg: 3.0, q_over_p: 0.02}
  biaxial_q_over_p: {mu_s: 1.5, published: 0.588,
                     source: "Section 2.3, equation 2: q/p' = sin(phi) = 0.588 at mu_s = 1.5"}
  # The paper calls its method close to the DEM without a number: the margins above decide it,
  # at both stops, for the method as published and with each wall's mobilised friction.
  method_against_dem: {stops: [paper, plateau]}

# The DEM model as the paper describes it (section 2, Table 1), for the report's list of what
# this reproduction does differently. Not compared numerically: the report sets each beside
# the configured value and says why they differ.
dem_model:
  software: "PFC-2D (Itasca), linear contact model"
  radius_min: 0.03
  radius_max: 0.05
  n_layers: 9
  tolerance: 1.0e-3
  H: 8.5
  cushion: 0.5
  wall_stop: 0.001
  wall_speed: "1e-4 m/s (section 2.4: quasi-static, close to Jiang et al. [30])"
  biaxial_sample: "4.2 m x 8.4 m between walls, 3,422 discs"
  figure5_scenes: "b = 2, 3, 4, 5, 6, 7, 8 m at phi = 30 deg"
  figure6_scenes: "phi = 20, 25, 30, 35 deg at b = 3 m"
  figure5_widths: [2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0]
  figure6_phis: [20.0, 25.0, 30.0, 35.0]
  friction_angle_at_mu_s_1_5: 36.0
