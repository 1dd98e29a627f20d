# rigid_fluid_momentum.yaml with DFSPH (two-sided: the water fills the periodic box). Two-way coupling conserves
# momentum: a 8 cm square rigid body (500 kg/m^3) moving at (0.5, 0.2) m/s through water
# at rest in a box 40 cm a side that is periodic in x and y (closed, with no walls to take momentum), no gravity.
# The water sees the body's particles as moving Akinci boundary particles and the body gathers the equal and opposite
# force, so the total momentum of water and body stays what it was.
scene:
  dimensions: 2
  end: 1
  fps: 100
  particle_spacing: 0.01
  periodic: {x: [0, 0.4], y: [0, 0.4]}
  output: {format: none}
behaviors:
  water: {plugin: fluid, rest_density: 1000, viscosity: 1.0e-6, pressure_solver: dfsph, free_surface: false}
  body: {plugin: rigid, rest_density: 500}
sets:
  body:
    shape: {box: {min: [0.16, 0.16], max: [0.24, 0.24]}}
    velocity: [0.5, 0.2]
    behaviors: [body]
  below:
    shape: {box: {min: [0, 0], max: [0.4, 0.16]}}
    behaviors: [water]
  above:
    shape: {box: {min: [0, 0.24], max: [0.4, 0.4]}}
    behaviors: [water]
  left:
    shape: {box: {min: [0, 0.16], max: [0.16, 0.24]}}
    behaviors: [water]
  right:
    shape: {box: {min: [0.24, 0.16], max: [0.4, 0.24]}}
    behaviors: [water]
