# expect: checkpoint_keep_zero.yaml:6:49: error: 'keep' = 0 is out of range: expected how many checkpoints to keep, 1 to 1000
scene:
  dimensions: 2
  end: 1
  particle_spacing: 0.1
  output: {checkpoint: {every_frames: 10, keep: 0}}
behaviors:
  gravity: {plugin: gravity, g: [0, -9.81]}
sets:
  block:
    shape: {box: {min: [0, 0], max: [0.4, 0.3]}}
    behaviors: [gravity]
