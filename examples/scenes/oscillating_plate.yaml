# Oscillating plate after Gray, Monaghan & Swift 2001 (CMAME 190:6641): a plate L = 0.2 m long and H = 0.02 m thick
# (rho = 1000 kg/m^3, E = 2 MPa, nu = 0.3975), clamped over 0.06 m by pinned particles, starts with the first
# bending mode's velocity v_y(x) = Vf c0 [M (cos kx - cosh kx) - N (sin kx - sinh kx)] / Q, k L = 1.875,
# c0 = sqrt(E/rho) = 44.72 m/s, Vf = 0.01 (a tip amplitude of about 9 % of L, where linear theory holds).
# Euler-Bernoulli plate theory: period 0.2541 s (../shared/refdata/gray2001_oscillating_plate_analytic.csv).
# support_factor 1.5: the corrected-gradient solid's bending error grows with the support over the thickness; at 10
# particles across the period is within 3 % (plugins/elastic/README.md, "Oscillating plate").
# Open out/oscillating_plate/particles.pvd in ParaView and colour by elastic_von_mises.
scene:
  dimensions: 2
  end: 1.0
  fps: 100
  particle_spacing: 0.002
  support_factor: 1.5
  output: {dir: out/oscillating_plate}
behaviors:
  plate: {plugin: elastic, youngs_modulus: 2.0e6, poisson_ratio: 0.3975, rest_density: 1000}
sets:
  plate:
    shape: {box: {min: [-0.06, -0.01], max: [0.2, 0.01]}}
    pinned: {box: {min: [-0.06, -0.01], max: [0, 0.01]}}
    velocity:
      expression:
        - "0"
        - "0.01 * 44.72135955 * (4.137817858 * (cos(9.375 * x) - cosh(9.375 * x)) - 3.037553546 * (sin(9.375 * x) - sinh(9.375 * x))) / -8.275003464"
    behaviors: [plate]
