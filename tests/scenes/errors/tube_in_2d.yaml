# expect: tube_in_2d.yaml:8:19: error: a tube is a 3D shape (a 2D scene's cloth is a line: use 'sheet')
scene:
  dimensions: 2
  end: 1
  particle_spacing: 0.1
sets:
  skirt:
    shape: {tube: {center: [0, 0], radius: 1, height: 1}}
