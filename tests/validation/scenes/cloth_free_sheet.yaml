# A free sheet with stretch, bending and Kelvin-Voigt damping and no gravity, started with a velocity field that
# stretches, shears and bends it: internal forces only, so total momentum must stay what it was to round-off.
scene:
  dimensions: 3
  end: 0.2
  fps: 20
  particle_spacing: 0.02
  output: {dir: out/cloth_free_sheet}
behaviors:
  sheet: {plugin: cloth, stretch_stiffness: 200, bend_stiffness: 1.0e-4, damping: 1.0e-4, rest_density: 7.5}
sets:
  sheet:
    shape: {sheet: {origin: [0, 0, 0], u: [1, 0, 0], v: [0, 0, 1], size: [0.3, 0.2]}}
    velocity: {expression: ["0.2 * sin(20 * x)", "0.3 * cos(15 * z) * x", "0.1 * sin(10 * x + 5 * z)"]}
    behaviors: [sheet]
