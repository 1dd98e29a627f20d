# expect: emit_from_itself.yaml:12:18: error: set 'paint' cannot emit from its own particles (each emission would add sites for the next): name another set
scene:
  dimensions: 2
  end: 1
  particle_spacing: 0.1
behaviors:
  water: {plugin: fluid}
  body: {plugin: rigid}
sets:
  paint:
    shape: {box: {min: [0, 0], max: [1, 1]}}
    emit: {from: paint, rate: 100}
    behaviors: [water]
