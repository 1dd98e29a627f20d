# expect: sheet_zero_direction.yaml:11:34: error: sheet direction 'u' is the zero vector: expected a direction along the sheet
scene:
  dimensions: 2
  end: 1
  particle_spacing: 0.1
behaviors:
  cloth: {plugin: cloth}
sets:
  strip:
    shape:
      sheet: {origin: [0, 0], u: [0, 0], size: 1}
    behaviors: [cloth]
