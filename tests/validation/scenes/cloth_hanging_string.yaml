# A cotton strip (0.15 kg/m^2, membrane stiffness 1000 N/m) 1 m long, pinned at its top particle, swinging as a
# hanging chain from a small rigid-rotation start (0.1 rad/s). Inextensible continuum: omega_1 = (j_01 / 2) sqrt(g/L),
# j_01 = 2.4048 (the first zero of J0), T_1 = 1.6678 s. Undamped, so the energy test sees the integrator alone.
scene:
  dimensions: 2
  end: 10.0
  fps: 20
  particle_spacing: 0.05
  output: {dir: out/cloth_hanging_string}
behaviors:
  gravity: {plugin: gravity, g: [0, -9.81]}
  strip: {plugin: cloth, stretch_stiffness: 1000, rest_density: 3}
sets:
  strip:
    shape: {sheet: {origin: [0, 0], u: [0, -1], size: 1.0}}
    pinned: {box: {min: [-0.01, -0.01], max: [0.01, 0.01]}}
    velocity: {expression: ["-0.1*y", "0"]}
    behaviors: [gravity, strip]
