# Rigid bodies dropped into water (2D), two-way coupled: a cork block (240 kg/m^3), a pine block (500), an oak block
# (750) and a granite block (2700), 0.1 m squares, fall 0.2 m into a tank 1.6 m wide and 0.4 m deep. The water
# pushes back through their particles (plugins/rigid/README.md): cork, pine and oak come up and float at their
# Archimedes drafts (0.024, 0.05, 0.075 m; square blocks of relative density 0.21-0.79 may turn corner-down),
# granite sinks to the floor. Open out/rigid_splash/particles.pvd in ParaView; colour by set_index.
scene:
  dimensions: 2
  end: 4
  fps: 25
  particle_spacing: 0.01
  output: {dir: out/rigid_splash}
behaviors:
  gravity: {plugin: gravity, g: [0, -9.81]}
  water: {plugin: fluid, rest_density: 1000, viscosity: 1.0e-6}
  cork: {plugin: rigid, rest_density: 240}
  pine: {plugin: rigid, rest_density: 500}
  oak: {plugin: rigid, rest_density: 750}
  granite: {plugin: rigid, rest_density: 2700}
sets:
  cork:
    shape: {box: {min: [-0.65, 0.6], max: [-0.55, 0.7]}}
    behaviors: [gravity, cork]
  pine:
    shape: {box: {min: [-0.25, 0.6], max: [-0.15, 0.7]}}
    behaviors: [gravity, pine]
  oak:
    shape: {box: {min: [0.15, 0.6], max: [0.25, 0.7]}}
    behaviors: [gravity, oak]
  granite:
    shape: {box: {min: [0.55, 0.6], max: [0.65, 0.7]}}
    behaviors: [gravity, granite]
  water:
    shape: {box: {min: [-0.8, 0], max: [0.8, 0.4]}}
    behaviors: [gravity, water]
  tank:
    shape: {box: {min: [-0.8, 0], max: [0.8, 1.0]}, hollow: true, layers: 2, open_top: true}
    boundary: true
