# A 3D nozzle of 5 x 5 sites (a 0.08 m square at d = 2 cm) facing down, emitting layers at 1.5 m/s for 0.4 s into a
# box: a layer every d / v = 13.3 ms, 30 layers, 750 particles.
scene:
  dimensions: 3
  end: 0.5
  fps: 20
  particle_spacing: 0.02
  output: {format: none}
behaviors:
  gravity: {plugin: gravity, g: [0, -9.81, 0]}
  water: {plugin: fluid, rest_density: 1000, viscosity: 1.0e-6}
sets:
  jet:
    emit: {from: {sheet: {origin: [0.1, 0.4, 0.1], u: [1, 0, 0], v: [0, 0, 1], size: [0.08, 0.08]}}, velocity: [0, -1.5, 0], end: 0.4}
    behaviors: [gravity, water]
  box: {shape: {box: {min: [0, 0, 0], max: [0.3, 0.5, 0.3]}, hollow: true, layers: 2, open_top: true}, boundary: true}
