# expect: too_many_frames.yaml:5:8: error: end 3600 s at 1000 frames per second would write 3.6e+06 frames, more than the 1000000 a run may write; lower fps or end
scene:
  dimensions: 2
  end: 3600
  fps: 1000
  particle_spacing: 0.1
behaviors:
  gravity: {plugin: gravity, g: [0, -9.81]}
sets:
  block:
    shape: {box: {min: [0, 0], max: [0.4, 0.3]}}
    behaviors: [gravity]
