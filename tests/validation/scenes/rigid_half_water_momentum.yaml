# A half-rigid body in water (issue 11: "a rigid weight of 0.5 means half rigid"): an 8 cm square whose particles
# carry the rigid behavior (500 kg/m^3) and the water (1000 kg/m^3) at weight 0.5 each, moving at (0.5, 0.2) m/s
# through water at rest in a box 40 cm a side that is periodic in x and y (no walls to take momentum), no gravity.
# Each step the rigid half moves every particle halfway from where the water put it to the body's rigid motion, and
# the water's half couples to the water around it as fluid, the rest of its weight as a moving boundary; the total
# momentum stays what it was.
scene:
  dimensions: 2
  end: 1
  fps: 100
  particle_spacing: 0.01
  periodic: {x: [0, 0.4], y: [0, 0.4]}
  output: {format: none}
behaviors:
  water: {plugin: fluid, rest_density: 1000, viscosity: 1.0e-6, speed_of_sound: 20}
  body: {plugin: rigid, rest_density: 500}
sets:
  body:
    shape: {box: {min: [0.16, 0.16], max: [0.24, 0.24]}}
    velocity: [0.5, 0.2]
    behaviors: [{use: body, weight: 0.5}, {use: water, weight: 0.5}]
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
