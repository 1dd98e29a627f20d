# expect: max_particles_exceeded.yaml:11:12: error: set 'block' would hold 12 particles at particle_spacing 0.1 m (the scene 12, about 6 kB at about 500 B per particle), more than the scene's max_particles 10; raise particle_spacing or max_particles
scene:
  dimensions: 2
  end: 0.5
  particle_spacing: 0.1
  max_particles: 10
behaviors:
  gravity: {plugin: gravity, g: [0, -9.81]}
sets:
  block:
    shape: {box: {min: [0, 0], max: [0.4, 0.3]}}
    behaviors: [gravity]
