# Steady conduction through an aluminium bar 2 cm long (k = 237 W/(m K), c = 900 J/(kg K), rho = 2700 kg/m^3)
# between a heater held at 400 K and a cold wall held at 300 K, both pinned sets of the same metal: after twelve
# time constants of the slowest mode, L^2/(pi^2 alpha) = 0.42 s, the profile is linear.
scene:
  dimensions: 2
  end: 5
  fps: 1
  particle_spacing: 0.001
  periodic: {y: [0, 0.008]}
  output: {format: none}
behaviors:
  bar_heat: {plugin: heat, conductivity: 237, heat_capacity: 900, initial_temperature: 300}
  heater: {plugin: heat, conductivity: 237, heat_capacity: 900, fixed_temperature: 400}
  cold: {plugin: heat, conductivity: 237, heat_capacity: 900, fixed_temperature: 300}
sets:
  hot_wall:
    shape: {box: {min: [-0.004, 0], max: [0, 0.008]}}
    density: 2700
    pinned: true
    behaviors: [heater]
  bar:
    shape: {box: {min: [0, 0], max: [0.02, 0.008]}}
    density: 2700
    behaviors: [bar_heat]
  cold_wall:
    shape: {box: {min: [0.02, 0], max: [0.024, 0.008]}}
    density: 2700
    pinned: true
    behaviors: [cold]
