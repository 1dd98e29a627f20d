# expect: shape_cut_on_sheet.yaml:8:63: error: 'cut' is for boxes and spheres; a sheet or tube is one particle thick
scene:
  dimensions: 2
  end: 1
  particle_spacing: 0.1
sets:
  wall:
    shape: {sheet: {origin: [0, 0], u: [1, 1], size: 1}, cut: [{box: {min: [0, 0], max: [0.2, 0.2]}}]}
    boundary: true
