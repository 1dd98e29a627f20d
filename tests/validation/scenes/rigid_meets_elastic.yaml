# A rigid box (rest density 1000 kg/m^3) and a rubber block (E = 100 kPa, nu = 0.3, 1000 kg/m^3, carrying the
# `contact` behavior), 0.1 m a side and 0.1 m apart, thrown at each other at 0.5 m/s. No gravity, no walls, no
# fluid: only the contact between a rigid body and a contact set can turn them back.
scene:
  dimensions: 2
  end: 0.4
  fps: 100
  particle_spacing: 0.01
  output: {format: none}
behaviors:
  stone: {plugin: rigid, rest_density: 1000, friction: 0.5, restitution: 0.5}
  rubber: {plugin: elastic, youngs_modulus: 1.0e5, poisson_ratio: 0.3, rest_density: 1000}
  touch: {plugin: contact, friction: 0.5, restitution: 0.5}
sets:
  box:
    shape: {box: {min: [0, 0], max: [0.1, 0.1]}}
    velocity: [0.5, 0]
    behaviors: [stone]
  block:
    shape: {box: {min: [0.2, 0], max: [0.3, 0.1]}}
    velocity: [-0.5, 0]
    behaviors: [rubber, touch]
