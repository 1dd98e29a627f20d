# expect: pinned_box_sequence_empty.yaml:9:19: error: expected a box {min, max} or a sequence of them for 'box' of 'pinned', got an empty sequence
scene:
  dimensions: 2
  end: 1
  particle_spacing: 0.1
sets:
  block:
    shape: {box: {min: [0, 0], max: [1, 1]}}
    pinned: {box: []}
