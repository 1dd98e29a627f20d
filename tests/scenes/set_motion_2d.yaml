# A plate whose left end is pinned and whose particles start with a velocity field in their position; no forces.
scene:
  dimensions: 2
  end: 0.5
  fps: 10
  particle_spacing: 0.01
  output: {format: none}
behaviors:
  heat: {plugin: heat}
sets:
  plate:
    shape: {box: {min: [0, 0], max: [0.2, 0.02]}}
    pinned: {box: {min: [0, 0], max: [0.03, 0.02]}}
    velocity: {expression: ["0.1 * x", "0.05 * sin(pi * x / 0.2) - y^2"]}
    behaviors: [heat]
