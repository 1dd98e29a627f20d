# A box floating in water (2D): a plank 0.6 m wide and 0.2 m tall of half the water's density (500 kg/m^3) dropped
# onto the water of a tank 1.6 m wide and 0.4 m deep, released with its bottom on the surface. It sinks, bobs and
# settles upright at the Archimedes draft (rho_b / rho_f) H_b = 0.1 m, pushed up through its particles by the water's
# pressure (the one solid-fluid coupling, plugins/rigid/README.md). (A square of this density would float corner
# down: its upright position is unstable for relative densities between about 0.21 and 0.79; this plank's
# metacentric height B^2 / (12 D) - (H - D) / 2 = 0.25 m is positive.) Open out/floating_box/particles.pvd.
scene:
  dimensions: 2
  end: 6
  fps: 50
  particle_spacing: 0.01
  output: {dir: out/floating_box}
behaviors:
  gravity: {plugin: gravity, g: [0, -9.81]}
  water: {plugin: fluid, rest_density: 1000, viscosity: 1.0e-6}
  box: {plugin: rigid, rest_density: 500}
sets:
  box:
    shape: {box: {min: [-0.3, 0.4], max: [0.3, 0.6]}}
    behaviors: [gravity, box]
  water_left:
    shape: {box: {min: [-0.8, 0], max: [-0.3, 0.4]}}
    behaviors: [gravity, water]
  water_right:
    shape: {box: {min: [0.3, 0], max: [0.8, 0.4]}}
    behaviors: [gravity, water]
  water_under:
    shape: {box: {min: [-0.3, 0], max: [0.3, 0.4]}}
    behaviors: [gravity, water]
  tank:
    shape: {box: {min: [-0.8, 0], max: [0.8, 0.7]}, hollow: true, layers: 2, open_top: true}
    boundary: true
