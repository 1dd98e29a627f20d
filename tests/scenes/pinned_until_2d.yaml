# A block held by pins until 0.25 s under gravity, then free: it stays in place to 0.25 s and falls from rest after.
scene:
  dimensions: 2
  end: 0.5
  fps: 20
  particle_spacing: 0.01
  output: {format: none}
behaviors:
  fall: {plugin: gravity, g: [0, -9.81]}
sets:
  block:
    shape: {box: {min: [0, 0], max: [0.05, 0.05]}}
    pinned: {until: 0.25}
    behaviors: [fall]
