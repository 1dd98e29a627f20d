# expect: mesh_unknown_set.yaml:6:38: error: 'mesh' names set 'watr', which the scene does not define; did you mean 'water'? (defined: water, tank)
scene:
  dimensions: 3
  end: 1
  particle_spacing: 0.1
  output: {dir: out/x, mesh: {sets: [watr]}}
behaviors:
  fall: {plugin: gravity}
sets:
  water: {shape: {box: {min: [0, 0, 0], max: [1, 1, 1]}}, behaviors: [fall]}
  tank: {shape: {box: {min: [0, 0, 0], max: [2, 2, 2]}, hollow: true}, boundary: true}
