# A square drop of water without gravity: surface tension (the cohesion plugin) pulls it round, while the fluid
# alone keeps it square. Water's viscosity; c = 40 m/s keeps the compression the tension causes at about 2 %
# (mean; 4 % at most), where 10 m/s let it reach 19 %. Run: USPH_PLUGIN_PATH=<build dir> usph run cohesion_drop.yaml
scene:
  dimensions: 2
  end: 0.5
  fps: 20
  particle_spacing: 0.01
  output: {dir: out/cohesion_drop}
behaviors:
  water: {plugin: fluid, rest_density: 1000, viscosity: 1.0e-6, speed_of_sound: 40, hydrostatic_start: false}
  tension: {plugin: cohesion, tension: 1}
sets:
  drop:
    shape: {box: {min: [0, 0], max: [0.2, 0.2]}}
    behaviors: [water, tension]
