# Checkpoint test scene (tests/output/test_checkpoint.cpp): a plank of half the water's density dropped onto water
# in a small tank, so the checkpoint carries fluid channels, a rigid body's motion (instance state, ABI 1.3
# save_state), the step-size controller mid-flow, and a jet pouring in from an emitter (the store grows: the
# checkpoint carries the grown sets and the emitter's state). 2D, spacing 0.02 m, about 900 particles, 60 more by 0.3 s.
scene:
  dimensions: 2
  end: 0.4
  fps: 20
  particle_spacing: 0.02
  output:
    checkpoint: {every_frames: 2, keep: 2}
behaviors:
  gravity: {plugin: gravity, g: [0, -9.81]}
  water: {plugin: fluid, rest_density: 1000, viscosity: 1.0e-6}
  plank: {plugin: rigid, rest_density: 500}
sets:
  plank:
    shape: {box: {min: [-0.2, 0.34], max: [0.2, 0.44]}}
    behaviors: [gravity, plank]
  water:
    shape: {box: {min: [-0.4, 0], max: [0.4, 0.3]}}
    behaviors: [gravity, water]
  tank:
    shape: {box: {min: [-0.4, 0], max: [0.4, 0.6]}, hollow: true, layers: 2, open_top: true}
    boundary: true
  jet:
    emit: {from: {sheet: {origin: [0.26, 0.5], u: [1, 0], size: 0.06}}, velocity: [0, -1], start: 0.05, end: 0.3}
    behaviors: [gravity, water]
