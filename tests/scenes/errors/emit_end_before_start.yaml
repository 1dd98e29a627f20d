# expect: emit_end_before_start.yaml:11:92: error: an emitter's 'end' must come after its 'start'
scene:
  dimensions: 2
  end: 1
  particle_spacing: 0.1
behaviors:
  water: {plugin: fluid}
  body: {plugin: rigid}
sets:
  jet:
    emit: {from: {sheet: {origin: [0, 1], u: [1, 0], size: 0.5}}, rate: 10, start: 2, end: 1}
    behaviors: [water]
