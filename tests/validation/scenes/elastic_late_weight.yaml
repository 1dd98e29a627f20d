# A block whose elastic weight rises from 0 to 1 over its first 10 ms, with no behavior that has a pair pass: after
# setup no neighbor lists exist, so no rest shape can be captured (the plugin says so once).
scene:
  dimensions: 2
  end: 0.05
  fps: 100
  particle_spacing: 0.01
  output: {format: none}
behaviors:
  gravity: {plugin: gravity, g: [0, -9.81]}
  rubber: {plugin: elastic, youngs_modulus: 1.0e5, poisson_ratio: 0.3, rest_density: 1000}
sets:
  block:
    shape: {box: {min: [0, 0], max: [0.05, 0.05]}}
    behaviors: [gravity, {use: rubber, weight: [[0, 0], [0.01, 1]]}]
