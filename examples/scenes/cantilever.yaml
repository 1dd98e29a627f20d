# A cantilever sagging under its own weight: the plate of oscillating_plate.yaml (L = 0.2 m free, H = 0.02 m thick,
# rho = 1000 kg/m^3, nu = 0.3975) ten times stiffer (E = 20 MPa, a stiff rubber), clamped over 0.06 m by pinned
# particles, released straight under gravity. Euler-Bernoulli (plane strain, E' = E/(1 - nu^2)): tip deflection
# w L^4 / (8 E' I) = 1.5 rho g L^4 / (E' H^2) = 2.48 mm. Released, the plate would swing about it with the period
# 0.0804 s of its first mode (omega_1 = 78 rad/s); damping 160 1/s (about 2 omega_1: the first mode critically
# damped, every mode decaying at least as exp(-80 t)) settles it within 0.2 s. The clamp pins the body, so the damping
# acts on its whole velocity.
scene:
  dimensions: 2
  end: 0.3
  fps: 200
  particle_spacing: 0.002
  support_factor: 1.5
  output: {dir: out/cantilever}
behaviors:
  gravity: {plugin: gravity, g: [0, -9.81]}
  plate: {plugin: elastic, youngs_modulus: 2.0e7, poisson_ratio: 0.3975, rest_density: 1000, damping: 160}
sets:
  plate:
    shape: {box: {min: [-0.06, -0.01], max: [0.2, 0.01]}}
    pinned: {box: {min: [-0.06, -0.01], max: [0, 0.01]}}
    behaviors: [gravity, plate]
