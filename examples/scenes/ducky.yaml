# The rubber duck (Lenaerts & Dutre 2009, Fig. 7), 2D: red resin (700 kg/m^3) fills a duck-shaped mould (a body disc
# and a head disc; the mould is a block whose points the duck's sets hold are left out, README "Scenes"). The resin
# hardens from 0.4 to 0.8 s (fluid -> elastic by weight tracks), the mould below its parting line is let go at 1.2 s
# (`pinned: {until: 1.2}`) and dissolves into weightless grains, the duck drops 0.5 m into a tank of water, floats (it is lighter), and
# turns back to liquid resin from 4.5 to 5 s, which spreads on the water. Not as in the paper: the resin starts in
# the mould (no pour from a column), and the mould dissolves into grains that the
# duck pushes aside. Open out/ducky/particles.pvd; colour by
# weight.elastic or set_index.
scene:
  dimensions: 2
  end: 6
  fps: 25
  particle_spacing: 0.01
  max_speed: 8              # m/s: the drop reaches about 3.5; faster means the run blew up
  output: {dir: out/ducky}
behaviors:
  gravity: {plugin: gravity, g: [0, -9.81]}
  water: {plugin: fluid, rest_density: 1000, viscosity: 1.0e-6}
  resin: {plugin: fluid, rest_density: 700, viscosity: 1.0e-3}
  rubber: {plugin: elastic, youngs_modulus: 2.0e5, poisson_ratio: 0.3, rest_density: 700, damping: 20}
  touch: {plugin: contact, friction: 0}     # a greased mould: with friction the cast duck sticks in it
sets:
  duck_body:
    shape: {sphere: {center: [0, 0.96], radius: 0.08}}
    behaviors:
      - gravity
      - touch
      - {use: resin, weight: [[0.4, 1], [0.8, 0], [4.5, 0], [5.0, 1]]}
      - {use: rubber, weight: [[0.4, 0], [0.8, 1], [4.5, 1], [5.0, 0]]}
  duck_head:
    shape: {sphere: {center: [0.06, 1.07], radius: 0.045}}
    behaviors:
      - gravity
      - touch
      - {use: resin, weight: [[0.4, 1], [0.8, 0], [4.5, 0], [5.0, 1]]}
      - {use: rubber, weight: [[0.4, 0], [0.8, 1], [4.5, 1], [5.0, 0]]}
  # The mould below the parting line through the head's centre (above it the cavity only widens downward, so the
  # duck can drop out), held until 1.2 s, then loose grains that fall with it.
  mould_bottom:
    shape: {box: {min: [-0.14, 0.84], max: [0.16, 1.07]}}
    density: 2000
    pinned: {until: 1.2}
    # Released, the grains are weightless and only pushed aside by the duck (contact): heavy grains falling with
    # it squeezed the water against the floor, or each other into the tank's corners, until the run blew up. They
    # do not see the water, nor it them.
    interacts_with: [duck_body, duck_head, mould_bottom, mould_top, tank]
    behaviors: [touch]
  mould_top:
    shape: {box: {min: [-0.14, 1.07], max: [0.16, 1.15]}}
    density: 2000
    pinned: true
    behaviors: [touch]
  water:
    shape: {box: {min: [-0.6, 0], max: [0.6, 0.3]}}
    interacts_with: [water, duck_body, duck_head, mould_top, tank]
    behaviors: [gravity, water]
  tank:
    shape: {box: {min: [-0.6, 0], max: [0.6, 1.4]}, hollow: true, layers: 2, open_top: true}
    boundary: true
