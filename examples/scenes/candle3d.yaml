# Melting candle (Lenaerts & Dutre 2009, Fig. 6), 3D: the paraffin candle of candle.yaml as a square prism (scene
# shapes are boxes and spheres), 4 x 4 cm and 10 cm tall at 4 mm spacing, glued by its pinned base to a table of
# solid wax, under a flame (a small pinned block held at 700 K on the top centre); the materials, the melting range
# 328-333 K and the stated (non-physical) conductivity and stiffness are those of candle.yaml, which describes the
# run. Open out/candle3d/particles.pvd in ParaView; colour by temperature or weight.elastic.
scene:
  dimensions: 3
  end: 6
  fps: 25
  particle_spacing: 0.004
  max_speed: 5            # m/s: wax never runs that fast; faster means the run blew up
  output: {dir: out/candle3d}
behaviors:
  gravity: {plugin: gravity, g: [0, -9.81, 0]}
  wax_heat: {plugin: heat, conductivity: 225, heat_capacity: 2500, initial_temperature: 293.15}
  flame: {plugin: heat, conductivity: 225, heat_capacity: 2500, fixed_temperature: 700}
  solid_wax: {plugin: elastic, youngs_modulus: 2.0e5, poisson_ratio: 0.3, rest_density: 900}
  liquid_wax: {plugin: fluid, rest_density: 900, viscosity: 3.0e-6, speed_of_sound: 10}
sets:
  wax:
    shape: {box: {min: [-0.02, 0, -0.02], max: [0.02, 0.1, 0.02]}}
    pinned: {box: {min: [-0.02, 0, -0.02], max: [0.02, 0.008, 0.02]}}
    behaviors:
      - gravity
      - wax_heat
      - {use: solid_wax, weight: [[328.15, 1], [333.15, 0]], driver: temperature}
      - {use: liquid_wax, weight: [[328.15, 0], [333.15, 1]], driver: temperature}
  flame:
    # 16 mm square (32 particles): 16 % of the top, as the 2D flame's 20 %; an 8 mm one melted 0.3 % by 1.5 s.
    shape: {box: {min: [-0.008, 0.1, -0.008], max: [0.008, 0.108, 0.008]}}
    density: 900
    pinned: true
    behaviors: [flame]
  # The table: a pinned slab of solid wax (no heat: it insulates), so the fluid sees it as a wall and a drip that
  # solidifies on it bonds to it (an elastic particle has no contact with a static boundary).
  table:
    shape: {box: {min: [-0.06, -0.008, -0.06], max: [0.06, 0, 0.06]}}
    pinned: true
    behaviors: [solid_wax]
  # Walls keep splashes on the table: 15 cm tall, since drops landing at 1.4 m/s throw single particles 11 cm up
  # (one flew over 6 cm walls and fell until it passed max_speed).
  walls:
    shape: {box: {min: [-0.06, 0, -0.06], max: [0.06, 0.15, 0.06]}, hollow: true, layers: 2, open_top: true}
    boundary: true
