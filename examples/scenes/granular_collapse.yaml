# Granular column collapse (2D, planar): a column of dry sand 0.1 m wide and 0.2 m tall (aspect ratio a = H0/L0 = 2)
# against a back wall on a rough floor, released at once. It slumps and spreads to a runout L_inf; experiments give
# (L_inf - L0)/L0 = lambda a with lambda 1.2-1.8 (Lube et al. 2005, Lajeunesse et al. 2005), i.e. 2.4-3.6 at a = 2
# (../shared/refdata/granular_column_collapse_scaling.csv). Dry sand: bulk density 1600 kg/m^3, friction angle 30 deg,
# no cohesion; shear modulus 4e5 Pa (plugins/sand/README.md: max(1e5, 100 rho g H0)). The walls are 4 cm thick, so
# they hold at least two layers (the support's reach) at every spacing the granular_resolution study runs (to 16 mm). The sand's pressure is the
# fluid behavior's (no viscosity of its own). Open out/granular_collapse/particles.pvd; colour by sand_yielding.
scene:
  dimensions: 2
  end: 1.5
  fps: 50
  particle_spacing: 0.004
  max_speed: 10           # m/s: the collapse reaches about 2; faster means the run blew up
  output: {dir: out/granular_collapse}
behaviors:
  gravity: {plugin: gravity, g: [0, -9.81]}
  grains: {plugin: sand, rest_density: 1600, friction_angle: 30, shear_modulus: 4.0e5}
  grain_pressure: {plugin: fluid, rest_density: 1600, viscosity: 0, speed_of_sound: 20}
sets:
  column:
    shape: {box: {min: [0, 0], max: [0.1, 0.2]}}
    behaviors: [gravity, grains, grain_pressure]
  floor:
    shape: {box: {min: [-0.04, -0.04], max: [0.6, 0]}}
    boundary: true
  back_wall:
    shape: {box: {min: [-0.04, 0], max: [0, 0.3]}}
    boundary: true
