# expect: sheet_parallel_directions.yaml:11:51: error: sheet directions 'u' and 'v' are parallel: expected two directions spanning the sheet (default v = [0, 0, 1])
scene:
  dimensions: 3
  end: 1
  particle_spacing: 0.1
behaviors:
  cloth: {plugin: cloth}
sets:
  sheet:
    shape:
      sheet: {origin: [0, 0, 0], u: [1, 0, 0], v: [-2, 0, 0], size: [1, 1]}
    behaviors: [cloth]
