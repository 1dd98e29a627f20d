# expect: emit_without_from.yaml:11:11: error: missing required key 'from' in 'emit'
scene:
  dimensions: 2
  end: 1
  particle_spacing: 0.1
behaviors:
  water: {plugin: fluid}
  body: {plugin: rigid}
sets:
  jet:
    emit: {velocity: [0, -1]}
    behaviors: [water]
