# A rubber block (E = 1 MPa, nu = 0.3, 1000 kg/m^3), 0.1 m square (2D), released 2 cm above a floor under gravity,
# with the contact behavior (the rigid plugin's contact law, for solids without their own) and damping 50 1/s. It
# falls, lands, bounces a little and comes to rest on the floor instead of passing through it.
scene:
  dimensions: 2
  end: 1.5
  fps: 20
  particle_spacing: 0.01
  output: {format: none}
behaviors:
  gravity: {plugin: gravity, g: [0, -9.81]}
  rubber: {plugin: elastic, youngs_modulus: 1.0e6, poisson_ratio: 0.3, rest_density: 1000, damping: 50}
  touch: {plugin: contact, friction: 0.5}
sets:
  block:
    shape: {box: {min: [-0.05, 0.02], max: [0.05, 0.12]}}
    behaviors: [gravity, rubber, touch]
  floor:
    shape: {box: {min: [-0.3, -0.03], max: [0.3, 0]}}
    boundary: true
