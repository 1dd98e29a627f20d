# expect: sheet_v_in_2d.yaml:11:42: error: unknown key 'v' in 'sheet' (a line in a 2D scene: no 'v'); did you mean 'u'? (expected one of: origin, u, size)
scene:
  dimensions: 2
  end: 1
  particle_spacing: 0.1
behaviors:
  cloth: {plugin: cloth}
sets:
  strip:
    shape:
      sheet: {origin: [0, 0], u: [1, 0], v: [0, 1], size: 1}
    behaviors: [cloth]
