# A plank of the water's density (1000 kg/m^3), 0.6 m wide and 0.2 m tall (2D), held under 0.1 m of water in a tank
# 1.6 m wide and 0.4 m deep:
# neutrally buoyant, it neither rises nor sinks once released.
scene:
  dimensions: 2
  end: 3
  fps: 50
  particle_spacing: 0.01
  output: {format: none}
behaviors:
  gravity: {plugin: gravity, g: [0, -9.81]}
  water: {plugin: fluid, rest_density: 1000, viscosity: 1.0e-6}
  box: {plugin: rigid, rest_density: 1000}
sets:
  box:
    shape: {box: {min: [-0.3, 0.1], max: [0.3, 0.3]}}
    behaviors: [gravity, box]
  water_left:
    shape: {box: {min: [-0.8, 0], max: [-0.3, 0.4]}}
    behaviors: [gravity, water]
  water_right:
    shape: {box: {min: [0.3, 0], max: [0.8, 0.4]}}
    behaviors: [gravity, water]
  water_under:
    shape: {box: {min: [-0.3, 0], max: [0.3, 0.1]}}
    behaviors: [gravity, water]
  water_over:
    shape: {box: {min: [-0.3, 0.3], max: [0.3, 0.4]}}
    behaviors: [gravity, water]
  tank:
    shape: {box: {min: [-0.8, 0], max: [0.8, 0.7]}, hollow: true, layers: 2, open_top: true}
    boundary: true
