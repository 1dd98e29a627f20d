# A nozzle of 11 sites (a 0.2 m line at d = 2 cm) pouring warm water into a tank at 200 particles/s, 1 m/s down,
# from 0.1 s to 0.6 s: 100 particles. The heat behavior gives the emitted water its initial temperature (ABI 1.4
# particles_added), as setup gives the water already in the tank.
scene:
  dimensions: 2
  end: 0.8
  fps: 20
  particle_spacing: 0.02
  output: {format: none}
behaviors:
  gravity: {plugin: gravity, g: [0, -9.81]}
  water: {plugin: fluid, rest_density: 1000, viscosity: 1.0e-6}
  warm: {plugin: heat, initial_temperature: 330}
sets:
  pool:
    shape: {box: {min: [0, 0], max: [0.6, 0.1]}}
    behaviors: [gravity, water]
  jet:
    emit: {from: {sheet: {origin: [0.2, 0.5], u: [1, 0], size: 0.2}}, velocity: [0, -1], rate: 200, start: 0.1, end: 0.6}
    behaviors: [gravity, water, warm]
  tank: {shape: {box: {min: [0, 0], max: [0.6, 0.8]}, hollow: true, layers: 2, open_top: true}, boundary: true}
