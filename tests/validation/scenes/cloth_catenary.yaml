# A cotton strip (0.15 kg/m^2 at d = 2 cm: rest_density 7.5 kg/m^3; membrane stiffness 1000 N/m) 1 m long, pinned at
# both end particles 1 m apart, so it starts taut and sags by its stretch alone: the elastic catenary (Irvine 1981).
# Air drag 30 1/s (about twice the first mode's 16 rad/s) settles it; the static shape does not depend on it.
scene:
  dimensions: 2
  end: 3.0
  fps: 10
  particle_spacing: 0.02
  output: {dir: out/cloth_catenary}
behaviors:
  gravity: {plugin: gravity, g: [0, -9.81]}
  strip: {plugin: cloth, stretch_stiffness: 1000, rest_density: 7.5, air_drag: 30}
sets:
  strip:
    shape: {sheet: {origin: [0, 0], u: [1, 0], size: 1.0}}
    pinned: {box: [{min: [-0.005, -0.005], max: [0.005, 0.005]}, {min: [0.995, -0.005], max: [1.005, 0.005]}]}
    behaviors: [gravity, strip]
