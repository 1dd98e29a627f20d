# expect: shape_cut_not_a_sequence.yaml:8:51: error: expected a sequence of boxes and spheres for 'cut' (each {box: {min, max}} or {sphere: {center, radius}}), got a mapping
scene:
  dimensions: 2
  end: 1
  particle_spacing: 0.1
sets:
  mould:
    shape: {box: {min: [0, 0], max: [1, 1]}, cut: {sphere: {center: [0.5, 0.5], radius: 0.2}}}
    boundary: true
