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
