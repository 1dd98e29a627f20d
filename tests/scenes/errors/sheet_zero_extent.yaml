# expect: sheet_zero_extent.yaml:9:80: error: a sheet needs a size > 0 along v (got 0 m): a sheet of zero extent holds no cloth
scene:
  dimensions: 3
  end: 1
  particle_spacing: 0.1
behaviors:
  cloth: {plugin: cloth}
sets:
  sheet: {shape: {sheet: {origin: [0, 0, 0], u: [1, 0, 0], v: [0, 0, 1], size: [1, 0]}}, behaviors: [cloth]}
