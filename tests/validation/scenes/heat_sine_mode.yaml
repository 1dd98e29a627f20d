# A sinusoidal temperature mode in aluminium (k = 237 W/(m K), c = 900 J/(kg K), rho = 2700 kg/m^3), periodic in
# x and y: T = 300 K + 10 K sin(2 pi x / L), L = 4 cm, decays as exp(-alpha k^2 t) with alpha = k/(rho c)
# = 9.75e-5 m^2/s, a time constant of 0.416 s. The test sets the initial mode and compares after one time constant.
scene:
  dimensions: 2
  end: 0.416
  fps: 10
  particle_spacing: 0.001
  periodic: {x: [0, 0.04], y: [0, 0.008]}
  output: {format: none}
behaviors:
  aluminium: {plugin: heat, conductivity: 237, heat_capacity: 900, initial_temperature: 300}
sets:
  bar:
    shape: {box: {min: [0, 0], max: [0.04, 0.008]}}
    density: 2700
    behaviors: [aluminium]
