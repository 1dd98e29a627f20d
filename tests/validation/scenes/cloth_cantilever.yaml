# A card strip (0.5 mm thick, 800 kg/m^3: 0.4 kg/m^2, rest_density 100 kg/m^3 at d = 4 mm; E = 4 GPa: bending
# rigidity B = E t^3 / 12 = 0.0417 N m) clamped by three pinned particles at x <= 0 and sticking out 0.1 m, sagging
# under its own weight. Euler-Bernoulli for the strip the particles represent, each the centre of a cell d long: the
# last pinned particle's cell bends (its curvature term reaches the free strip), so the clamp is d/2 behind it, and
# the strip ends d/2 beyond the last particle: L_b = L + d = 0.104 m, w(x) = q x^2 (x^2 - 4 L_b x + 6 L_b^2) / (24 B),
# q = rho_A g; at the last particle, x = L + d/2: 1.34 mm, small against L (linear theory holds). The membrane stiffness is a fabric's 1e4 N/m,
# not the card's 2e6: a cantilever carries no axial force to first order, so it does not enter the answer, and the
# step is set by bending. Air drag 230 1/s (twice the first mode's 113 rad/s) settles it.
scene:
  dimensions: 2
  end: 0.3
  fps: 10
  particle_spacing: 0.004
  output: {dir: out/cloth_cantilever}
behaviors:
  gravity: {plugin: gravity, g: [0, -9.81]}
  card: {plugin: cloth, stretch_stiffness: 1.0e4, bend_stiffness: 0.0417, rest_density: 100, air_drag: 230}
sets:
  card:
    shape: {sheet: {origin: [-0.008, 0], u: [1, 0], size: 0.108}}
    pinned: {box: {min: [-0.009, -0.001], max: [0.001, 0.001]}}
    behaviors: [gravity, card]
