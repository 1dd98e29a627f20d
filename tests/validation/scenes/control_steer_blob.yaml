# A blob of water (a disc of radius 0.1 m, 2D, no gravity, 316 particles) steered into a square of control particles
# of about the same area (side 0.18 m, 324 particles) whose centre is 2 cm to the right, so every water particle is
# within the control particles' reach (2 H = 4 cm: fluid beyond it is not pulled): the attraction pulls the water in, the coverage
# switch-off stops the pull where the square is filled, and the velocity force (static control particles: target
# velocity 0) brings it to rest. The control particles are pinned and kept out of the water's own neighbor lists
# (interacts_with), so they take no volume; the control behavior sees them through its wide list.
scene:
  dimensions: 2
  end: 2.0
  fps: 20
  particle_spacing: 0.01
  output: {dir: out/control_steer_blob}
behaviors:
  water: {plugin: fluid, rest_density: 1000, viscosity: 1.0e-6, hydrostatic_start: false}
  steer: {plugin: control, attraction: 19.62, velocity_influence: 0.2}
sets:
  blob:
    shape: {sphere: {center: [0.07, 0], radius: 0.1}}
    behaviors: [water]
    interacts_with: [blob]
  target:
    shape: {box: {min: [0, -0.09], max: [0.18, 0.09]}}
    pinned: true
    overlaps: true
    behaviors: [steer]
