# expect: mesh_in_2d.yaml:6:30: error: surface meshes are 3D only: a 2D scene's particles are drawn by `usph render` (remove 'mesh' or set dimensions: 3)
scene:
  dimensions: 2
  end: 1
  particle_spacing: 0.1
  output: {dir: out/x, mesh: {sets: [water]}}
behaviors:
  fall: {plugin: gravity}
sets:
  water: {shape: {box: {min: [0, 0], max: [1, 1]}}, behaviors: [fall]}
