# expect: shape_cut_whole_shape.yaml:8:12: error: the shape of set 'mould' holds no particle at particle_spacing 0.100000 m (its 'cut' leaves out every point)
scene:
  dimensions: 2
  end: 1
  particle_spacing: 0.1
sets:
  mould:
    shape: {box: {min: [0, 0], max: [1, 1]}, cut: [{box: {min: [-1, -1], max: [2, 2]}}]}
    boundary: true
