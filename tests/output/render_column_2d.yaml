# A 1.0 x 0.5 m water column at rest in a tank: `usph render` must cover the column's projected area (test_render).
scene:
  dimensions: 2
  end: 0.001
  fps: 1000
  particle_spacing: 0.02
  output: {dir: out/render_column_2d}
behaviors:
  gravity: {plugin: gravity, g: [0, -9.81]}
  water: {plugin: fluid, rest_density: 1000, viscosity: 1.0e-6}
sets:
  column: {shape: {box: {min: [0, 0], max: [1, 0.5]}}, behaviors: [gravity, water]}
  tank: {shape: {box: {min: [0, 0], max: [2, 1]}, hollow: true, layers: 2, open_top: true}, boundary: true}
