# Two cotton sheets (0.15 kg/m^2: rest_density 7.5 kg/m^3 at d = 2 cm; membrane stiffness 1000 N/m; bending 1e-5 N m):
# one 0.6 x 0.6 m pinned at its two top corners, sagging into a curtain; one dropped flat onto a ball of 0.15 m radius
# (the contact behavior holds it there), where a shower of water (an emitter, 1.5 m/s) pours onto it from 0.3 s to
# 1.5 s and runs off its folds into a tray. The water pushes the cloth through the one solid-fluid coupling (the cloth
# is a moving boundary to the fluid, and gathers the reaction). Air drag 2 1/s.
scene:
  dimensions: 3
  end: 2.0
  fps: 25
  particle_spacing: 0.02
  output: {dir: out/hanging_cloth}
  render: {camera: {position: [1.2, 1.1, 2.4], target: [0.0, 0.45, 0.0], up: [0, 1, 0], fov: 45}}
behaviors:
  gravity: {plugin: gravity, g: [0, -9.81, 0]}
  cotton: {plugin: cloth, stretch_stiffness: 1000, bend_stiffness: 1.0e-5, rest_density: 7.5, air_drag: 2}
  touch: {plugin: contact, friction: 0.4}
  water: {plugin: fluid, rest_density: 1000, viscosity: 1.0e-6}
sets:
  curtain:
    shape: {sheet: {origin: [-0.9, 1.1, -0.3], u: [0, 0, 1], v: [0, -1, 0], size: [0.6, 0.6]}}
    pinned: {box: [{min: [-0.91, 1.09, -0.31], max: [-0.89, 1.11, -0.29]}, {min: [-0.91, 1.09, 0.29], max: [-0.89, 1.11, 0.31]}]}
    behaviors: [gravity, cotton]
  drape:
    shape: {sheet: {origin: [-0.3, 0.7, -0.3], u: [1, 0, 0], v: [0, 0, 1], size: [0.6, 0.6]}}
    behaviors: [gravity, cotton, touch]
  shower:
    emit: {from: {sheet: {origin: [-0.06, 1.2, -0.06], u: [1, 0, 0], v: [0, 0, 1], size: [0.12, 0.12]}}, velocity: [0, -1.5, 0], start: 0.3, end: 1.5}
    behaviors: [gravity, water]
  ball:
    shape: {sphere: {center: [0, 0.45, 0], radius: 0.15}}
    boundary: true
  tray:
    shape: {box: {min: [-1.2, 0, -0.8], max: [0.8, 0.3, 0.8]}, hollow: true, layers: 1, open_top: true}
    boundary: true
