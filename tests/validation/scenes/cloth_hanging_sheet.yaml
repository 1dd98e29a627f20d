# A stretchy knit (0.15 kg/m^2 at d = 2 cm: rest_density 7.5 kg/m^3; membrane stiffness 50 N/m) 0.2 m wide and 0.5 m
# tall, pinned along its top edge, stretching under its own weight. Each particle is the centre of a cell d long, so
# the membrane reaches d/2 below the bottom row: its bottom row sinks rho_A g L (L + d) / (2 Y) = 3.83 mm (uniaxial
# stress; the pinned edge, which holds the width, stiffens the top by less than 1 - nu^2 = 3 %). Air drag 100 1/s
# (about twice the first stretch mode's 57 rad/s) settles it; the static state does not depend on it.
scene:
  dimensions: 3
  end: 1.0
  fps: 10
  particle_spacing: 0.02
  output: {dir: out/cloth_hanging_sheet}
behaviors:
  gravity: {plugin: gravity, g: [0, -9.81, 0]}
  knit: {plugin: cloth, stretch_stiffness: 50, rest_density: 7.5, air_drag: 100}
sets:
  knit:
    shape: {sheet: {origin: [0, 0, 0], u: [1, 0, 0], v: [0, -1, 0], size: [0.2, 0.5]}}
    pinned: {box: {min: [-0.005, -0.005, -0.005], max: [0.205, 0.005, 0.005]}}
    behaviors: [gravity, knit]
