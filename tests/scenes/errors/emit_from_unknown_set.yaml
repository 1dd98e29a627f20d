# expect: emit_from_unknown_set.yaml:12:18: error: emitter of set 'paint' emits from set 'skrit', which the scene does not define; did you mean 'skirt'?
scene:
  dimensions: 2
  end: 1
  particle_spacing: 0.1
behaviors:
  water: {plugin: fluid}
  body: {plugin: rigid}
sets:
  skirt: {shape: {box: {min: [0, 0], max: [1, 1]}}, behaviors: [water]}
  paint:
    emit: {from: skrit, rate: 100}
    behaviors: [water]
