# expect: emit_into_rigid_set.yaml:12:11: error: set 'bricks' carries 'body' (plugin 'rigid': one body per set, fixed at setup), so it cannot take emitted particles; emit into a set of fluid instead
scene:
  dimensions: 2
  end: 1
  particle_spacing: 0.1
behaviors:
  water: {plugin: fluid}
  body: {plugin: rigid}
sets:
  bricks:
    shape: {box: {min: [0, 0], max: [1, 1]}}
    emit: {from: {sheet: {origin: [0, 2], u: [1, 0], size: 0.5}}, velocity: [0, -1]}
    behaviors: [body]
