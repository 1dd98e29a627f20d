# Melting candle (Lenaerts & Dutre 2009, Fig. 6), 2D: a paraffin candle 4 cm wide and 10 cm tall, glued to the table
# by its pinned base to a table of solid wax, under a flame (a small pinned block held at 700 K on the top centre). The wax carries heat
# and both an elastic and a fluid behavior whose weights follow its temperature through the melting range
# 328-333 K (55-60 C): solid below, liquid above, a blend between. The top melts into a pool that spills over the
# edge, runs down the side and, cooled by the body, solidifies on it (the rest shape is captured again there).
# Materials: paraffin rho = 900 kg/m^3, c = 2500 J/(kg K); molten paraffin nu = 3e-6 m^2/s. Chosen for a run of
# seconds rather than minutes (stated, not physical): conductivity 225 W/(m K), so alpha = 1e-4 m^2/s (paraffin's
# is 1.1e-7: its flame takes minutes to make a pool), and a soft solid, E = 200 kPa (paraffin's is near 100 MPa,
# whose sound speed would need 25 times more steps). Open out/candle/particles.pvd in ParaView; colour by
# temperature or weight.elastic. stats.csv's mean_weight.fluid of the set `wax` is the melted share.
scene:
  dimensions: 2
  end: 6
  fps: 25
  particle_spacing: 0.002
  max_speed: 5            # m/s: wax never runs that fast; faster means the run blew up
  output: {dir: out/candle}
behaviors:
  gravity: {plugin: gravity, g: [0, -9.81]}
  wax_heat: {plugin: heat, conductivity: 225, heat_capacity: 2500, initial_temperature: 293.15}
  flame: {plugin: heat, conductivity: 225, heat_capacity: 2500, fixed_temperature: 700}
  solid_wax: {plugin: elastic, youngs_modulus: 2.0e5, poisson_ratio: 0.3, rest_density: 900}
  liquid_wax: {plugin: fluid, rest_density: 900, viscosity: 3.0e-6, speed_of_sound: 10}
sets:
  wax:
    shape: {box: {min: [-0.02, 0], max: [0.02, 0.1]}}
    pinned: {box: {min: [-0.02, 0], max: [0.02, 0.006]}}
    behaviors:
      - gravity
      - wax_heat
      - {use: solid_wax, weight: [[328.15, 1], [333.15, 0]], driver: temperature}
      - {use: liquid_wax, weight: [[328.15, 0], [333.15, 1]], driver: temperature}
  flame:
    shape: {box: {min: [-0.004, 0.1], max: [0.004, 0.108]}}
    density: 900
    pinned: true
    behaviors: [flame]
  # The table: a pinned slab of solid wax (no heat: it insulates), so the fluid sees it as a wall and a drip that
  # solidifies on it bonds to it (an elastic particle has no contact with a static boundary).
  table:
    shape: {box: {min: [-0.1, -0.004], max: [0.1, 0]}}
    pinned: true
    behaviors: [solid_wax]
  # Walls keep splashes on the table.
  walls:
    shape: {box: {min: [-0.1, 0], max: [0.1, 0.15]}, hollow: true, layers: 2, open_top: true}
    boundary: true
