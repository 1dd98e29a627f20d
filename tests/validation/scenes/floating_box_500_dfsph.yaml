# floating_box_500.yaml with DFSPH.
# A plank 0.6 m wide and 0.2 m tall of 500 kg/m^3 (2D) in water 0.4 m deep, in a tank 1.6 m wide: Archimedes draft
# (rho_b / rho_f) H_b = 0.1 m. Released at half that draft (bottom at 0.35 m, the water under it filled to there), it
# sinks and settles upright (metacentric height B^2 / (12 D) - (H - D) / 2 > 0); the test averages the draft over
# the last second.
scene:
  dimensions: 2
  end: 4
  fps: 50
  particle_spacing: 0.01
  output: {format: none}
behaviors:
  gravity: {plugin: gravity, g: [0, -9.81]}
  water: {plugin: fluid, rest_density: 1000, viscosity: 1.0e-6, pressure_solver: dfsph}
  box: {plugin: rigid, rest_density: 500}
sets:
  box:
    shape: {box: {min: [-0.3, 0.35], max: [0.3, 0.55]}}
    behaviors: [gravity, box]
  water_left:
    shape: {box: {min: [-0.8, 0], max: [-0.3, 0.4]}}
    behaviors: [gravity, water]
  water_right:
    shape: {box: {min: [0.3, 0], max: [0.8, 0.4]}}
    behaviors: [gravity, water]
  water_under:
    shape: {box: {min: [-0.3, 0], max: [0.3, 0.35]}}
    behaviors: [gravity, water]
  tank:
    shape: {box: {min: [-0.8, 0], max: [0.8, 0.7]}, hollow: true, layers: 2, open_top: true}
    boundary: true
