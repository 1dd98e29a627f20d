# A drip without stress of its own meets the body (tests/validation/test_elastic.cpp, ElasticTransitions): one
# particle 1 d above a pinned rubber block bonds at setup to the 10 block particles within H, all on one side, so it
# carries no stress (elastic_state 2). Thrown down at 3 m/s it reaches the block's top layer, touches more
# stress-carrying particles than it has bonds, and fuses: it drops its bonds and captures afresh. Heat is there for
# its pair pass: captures after setup need the set to have neighbor lists.
scene:
  dimensions: 3
  end: 0.1
  fps: 100
  particle_spacing: 0.01
  output: {format: none}
behaviors:
  warm: {plugin: heat, conductivity: 1, heat_capacity: 1000, initial_temperature: 300}
  rubber: {plugin: elastic, youngs_modulus: 1.0e5, poisson_ratio: 0.3, rest_density: 1000}
sets:
  block:
    shape: {box: {min: [0, 0, 0], max: [0.05, 0.05, 0.05]}}
    pinned: true
    behaviors: [warm, rubber]
  drip:
    shape: {box: {min: [0.02, 0.05, 0.02], max: [0.03, 0.06, 0.03]}}
    velocity: [0, -3, 0]
    behaviors: [warm, rubber]
