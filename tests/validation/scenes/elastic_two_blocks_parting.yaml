# Two rubber blocks (E = 100 kPa, nu = 0.3, rho = 1000 kg/m^3), 0.1 m a side, touching along x = 0.1 (their facing
# particle rows one spacing apart), thrown apart at 0.5 m/s each. No gravity, no damping, no contact behavior. Here
# the right block is another elastic instance with the same properties: bonds form per instance, so the two are two
# bodies and part freely. The test also runs the variant where both use `rubber` (one body: they stay bonded).
scene:
  dimensions: 2
  end: 0.1
  fps: 100
  particle_spacing: 0.01
  output: {format: none}
behaviors:
  rubber: {plugin: elastic, youngs_modulus: 1.0e5, poisson_ratio: 0.3, rest_density: 1000}
  rubber_b: {plugin: elastic, youngs_modulus: 1.0e5, poisson_ratio: 0.3, rest_density: 1000}
sets:
  left:
    shape: {box: {min: [0, 0], max: [0.1, 0.1]}}
    velocity: [-0.5, 0]
    behaviors: [rubber]
  right:
    shape: {box: {min: [0.1, 0], max: [0.2, 0.1]}}
    velocity: [0.5, 0]
    behaviors: [rubber_b]
