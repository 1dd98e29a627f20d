# 2D hydrostatic column: a fluid 1 m deep at rest in a tank; after settling p(y) = rho0 g (H - y).
# The viscosity is honey-like (0.2 m^2/s), which keeps the square lattice square. With water's (1e-6) the column
# comes to rest as well (tests/validation/test_fluid_at_rest.cpp), but its lattice rearranges towards hexagonal,
# where the uncorrected SPH gradient reads 3.5 % weak, so the settled pressure runs 2-3.5 % steeper than rho0 g
# (fluid README, "Known failure modes").
scene:
  dimensions: 2
  end: 3.0
  fps: 10
  particle_spacing: 0.02
  output: {dir: out/hydrostatic2d}
behaviors:
  gravity: {plugin: gravity, g: [0, -9.81]}
  water: {plugin: fluid, rest_density: 1000, viscosity: 0.2, boundary_viscosity: 0.2, artificial_viscosity: 0.1}
sets:
  column:
    shape: {box: {min: [0, 0], max: [0.6, 1]}}
    behaviors: [gravity, water]
  tank:
    shape: {box: {min: [0, 0], max: [0.6, 1.3]}, hollow: true, layers: 2, open_top: true}
    boundary: true
