# expect: emit_layers_without_velocity.yaml:11:77: error: an emitter without 'rate' places a layer at its sites every d / |velocity| seconds: expected a 'velocity' other than zero, or a 'rate' in particles/s
scene:
  dimensions: 2
  end: 1
  particle_spacing: 0.1
behaviors:
  water: {plugin: fluid}
  body: {plugin: rigid}
sets:
  jet:
    emit: {from: {sheet: {origin: [0, 1], u: [1, 0], size: 0.5}}, velocity: [0, 0]}
    behaviors: [water]
