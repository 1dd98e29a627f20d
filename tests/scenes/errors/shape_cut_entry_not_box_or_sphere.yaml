# expect: shape_cut_entry_not_box_or_sphere.yaml:10:59: error: unknown key 'sheet' in an entry of 'cut' (expected one of: box, sphere)
scene:
  dimensions: 2
  end: 1
  particle_spacing: 0.1
sets:
  mould:
    shape:
      box: {min: [0, 0], max: [1, 1]}
      cut: [{sphere: {center: [0.5, 0.5], radius: 0.2}}, {sheet: {origin: [0, 0.5], size: 1}}]
    boundary: true
