# Taylor-Green vortex (Taylor & Green 1937), the decaying 2D periodic solution of the Navier-Stokes equations:
# u = -U e^(bt) cos(2 pi x/L) sin(2 pi y/L), v = U e^(bt) sin(2 pi x/L) cos(2 pi y/L), b = -8 pi^2 nu/L^2, so
# the kinetic energy decays as exp(-16 pi^2 nu t/L^2). L = 1 m, U = 1 m/s, Re = U L/nu = 100 (nu = 0.01 m^2/s),
# periodic in x and y, no gravity: one time constant L^2/(16 pi^2 nu) = 0.633 s. Reference:
# ../shared/refdata/taylor_green_2d_decay.csv (the exact solution as PySPH's taylor_green.py tabulates it).
scene:
  dimensions: 2
  end: 0.633
  fps: 50
  particle_spacing: 0.02
  periodic: {x: [0, 1], y: [0, 1]}
  output: {format: none}
behaviors:
  fluid: {plugin: fluid, rest_density: 1000, viscosity: 0.01, pressure_solver: dfsph, free_surface: false,
          reference_gravity: 0}  # no gravity: the step is bounded by the flow's own accelerations
sets:
  fluid:
    shape: {box: {min: [0, 0], max: [1, 1]}}
    velocity: {expression: ["-cos(2*pi*x)*sin(2*pi*y)",
                            "sin(2*pi*x)*cos(2*pi*y)"]}
    behaviors: [fluid]
