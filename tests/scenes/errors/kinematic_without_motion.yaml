# expect: kinematic_without_motion.yaml:9:16: error: a kinematic motion needs an 'angle' or an 'offset' (expressions in t), or 'skin: true'
scene:
  dimensions: 3
  end: 1
  particle_spacing: 0.1
sets:
  body:
    shape: {box: {min: [0, 0, 0], max: [1, 1, 1]}}
    kinematic: {center: [0, 0, 0]}
