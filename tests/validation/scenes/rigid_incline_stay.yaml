# A rigid 0.1 m square block (2D, 600 kg/m^3, friction 0.5: atan 0.5 = 26.6 degrees) on a flat floor under gravity
# tilted by 20 degrees, g = 9.81 (sin 20, -cos 20) m/s^2: the same as a 20 degree slope. It starts at rest on the floor.
scene:
  dimensions: 2
  end: 0.5
  fps: 20
  particle_spacing: 0.01
  output: {format: none}
behaviors:
  slope_gravity: {plugin: gravity, g: [3.355218, -9.218385]}
  block: {plugin: rigid, rest_density: 600, friction: 0.5}
sets:
  block:
    shape: {box: {min: [0, 0], max: [0.1, 0.1]}}
    behaviors: [slope_gravity, block]
  floor:
    shape: {box: {min: [-0.2, -0.03], max: [0.5, 0]}}
    boundary: true
