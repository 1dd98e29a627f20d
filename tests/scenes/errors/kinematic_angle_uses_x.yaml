# expect: kinematic_angle_uses_x.yaml:9:24: error: 'angle' expression '2 * x' uses x: a kinematic motion is a function of the time t alone
scene:
  dimensions: 3
  end: 1
  particle_spacing: 0.1
sets:
  body:
    shape: {box: {min: [0, 0, 0], max: [1, 1, 1]}}
    kinematic: {angle: "2 * x"}
