# Two blocks in contact, insulated (no other neighbors): paraffin wax at 330 K (k = 0.25 W/(m K), c = 2500 J/(kg K),
# rho = 900 kg/m^3) against water at 290 K (k = 0.6, c = 4186, rho = 1000). Total heat sum m c T is conserved.
scene:
  dimensions: 2
  end: 20
  fps: 1
  particle_spacing: 0.001
  output: {format: none}
behaviors:
  wax_heat: {plugin: heat, conductivity: 0.25, heat_capacity: 2500, initial_temperature: 330}
  water_heat: {plugin: heat, conductivity: 0.6, heat_capacity: 4186, initial_temperature: 290}
sets:
  wax:
    shape: {box: {min: [0, 0], max: [0.01, 0.01]}}
    density: 900
    behaviors: [wax_heat]
  water:
    shape: {box: {min: [0.01, 0], max: [0.02, 0.01]}}
    density: 1000
    behaviors: [water_heat]
