# expect: camera_at_target.yaml:6:31: error: the camera's position equals its target
scene:
  dimensions: 3
  end: 1
  particle_spacing: 0.1
  render: {camera: {position: [1, 1, 1], target: [1, 1, 1]}}
behaviors:
  fall: {plugin: gravity}
sets:
  water: {shape: {box: {min: [0, 0, 0], max: [1, 1, 1]}}, behaviors: [fall]}
