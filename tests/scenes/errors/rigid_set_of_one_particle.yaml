# expect: rigid_set_of_one_particle.yaml:10:12: error: set 'pebble' carries 'stone' (plugin 'rigid': one body per set) but its shape holds 1 particle at particle_spacing 0.100000 m (expected at least 2: a larger shape or a finer spacing)
scene:
  dimensions: 2
  end: 1
  particle_spacing: 0.1
behaviors:
  stone: {plugin: rigid, rest_density: 2500}
sets:
  pebble:
    shape: {box: {min: [0, 0], max: [0.1, 0.1]}}
    behaviors: [stone]
