# Two overlapping shapes (2D): a disc of radius 0.1 m at the origin, then a box [0, 0.2] x [-0.05, 0.05] that
# overlaps it. The box keeps only its points at least a spacing from the disc's: no two particles closer than a
# spacing.
scene:
  dimensions: 2
  end: 0.1
  particle_spacing: 0.01
  output: {format: none}
behaviors:
  gravity: {plugin: gravity, g: [0, 0]}
sets:
  disc:
    shape: {sphere: {center: [0, 0], radius: 0.1}}
    behaviors: [gravity]
  bar:
    shape: {box: {min: [0, -0.05], max: [0.2, 0.05]}}
    behaviors: [gravity]
