# The column collapse of granular_collapse.yaml at 8 mm, whose sand weight fades to 0 between 0.6 and 0.8 s, once
# the deposit has formed: the grains keep the fluid behavior's pressure throughout and flow on as a liquid
# (a mud turning to water), with no jump in speed at the transition.
scene:
  dimensions: 2
  end: 1.5
  fps: 50
  particle_spacing: 0.008
  max_speed: 10
  output: {format: none}
behaviors:
  gravity: {plugin: gravity, g: [0, -9.81]}
  grains: {plugin: sand, rest_density: 1600, friction_angle: 30, shear_modulus: 4.0e5}
  grain_pressure: {plugin: fluid, rest_density: 1600, viscosity: 0, speed_of_sound: 20}
sets:
  column:
    shape: {box: {min: [0, 0], max: [0.1, 0.2]}}
    behaviors: [gravity, {use: grains, weight: [[0.6, 1], [0.8, 0]]}, grain_pressure]
  floor:
    shape: {box: {min: [-0.024, -0.024], max: [1.2, 0]}}
    boundary: true
  back_wall:
    shape: {box: {min: [-0.024, 0], max: [0, 0.3]}}
    boundary: true
