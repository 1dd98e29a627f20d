# The rubber duck (Lenaerts & Dutre 2009, Fig. 7), 2D. A block of red resin (700 kg/m^3) slumps into a funnel and
# runs down a sprue into a duck-shaped cavity (a body disc and a head disc cut out of the mould block). It hardens
# from 1.4 to 1.8 s (fluid -> elastic by weight tracks); at 2 s the mould's two lower halves slide apart, the duck
# drops 0.5 m into a tank of water, floats (it is lighter), and turns back to liquid resin from 5 to 5.5 s, which
# spreads on the water. Open out/ducky/particles.pvd; colour by weight.elastic or set_index.
scene:
  dimensions: 2
  end: 6.5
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
  # The resin: 272 particles, about what the cavity holds below the sprue (267), slumping into the funnel.
  resin:
    shape: {box: {min: [-0.03, 1.26], max: [0.13, 1.43]}}
    behaviors:
      - gravity
      - {use: resin, weight: [[1.4, 1], [1.8, 0], [5.0, 0], [5.5, 1]]}
      - {use: rubber, weight: [[1.4, 0], [1.8, 1], [5.0, 1], [5.5, 0]]}
      - {use: touch, weight: [[1.4, 0], [1.8, 1], [5.0, 1], [5.5, 0]]}
  # The mould above the parting line through the head's centre (the cavity only widens downward from there, so the
  # duck can drop out), with the sprue: it stays.
  mould_top:
    shape:
      box: {min: [-0.14, 1.06], max: [0.16, 1.15]}
      cut: [{sphere: {center: [0.05, 1.06], radius: 0.045}}, {box: {min: [0.03, 1.06], max: [0.07, 1.15]}}]
    boundary: true
  # The funnel over the sprue: two straight walls at 45 degrees, two particle layers each (a lattice cut would make a
  # staircase whose steps hold a film of resin back).
  funnel_left:
    shape: {sheet: {origin: [0.025, 1.155], u: [-1, 1], size: 0.3}}
    boundary: true
  funnel_left_outer:
    shape: {sheet: {origin: [0.01793, 1.14793], u: [-1, 1], size: 0.3}}
    boundary: true
  funnel_right:
    shape: {sheet: {origin: [0.075, 1.155], u: [1, 1], size: 0.3}}
    boundary: true
  funnel_right_outer:
    shape: {sheet: {origin: [0.08207, 1.14793], u: [1, 1], size: 0.3}}
    boundary: true
  # The mould below the parting line, in two halves that slide apart from 2 to 2.5 s at 0.4 m/s.
  mould_left:
    shape:
      box: {min: [-0.14, 0.84], max: [0.01, 1.06]}
      cut: [{sphere: {center: [0, 0.96], radius: 0.08}}, {sphere: {center: [0.05, 1.06], radius: 0.045}}]
    density: 2000
    kinematic: {offset: ["-0.4 * (abs(t - 2) - abs(t - 2.5) + 0.5) / 2", "0"]}
    interacts_with: [resin, mould_left, mould_right, mould_top]
    behaviors: [touch]
  mould_right:
    shape:
      box: {min: [0.01, 0.84], max: [0.16, 1.06]}
      cut: [{sphere: {center: [0, 0.96], radius: 0.08}}, {sphere: {center: [0.05, 1.06], radius: 0.045}}]
    density: 2000
    kinematic: {offset: ["0.4 * (abs(t - 2) - abs(t - 2.5) + 0.5) / 2", "0"]}
    interacts_with: [resin, mould_left, mould_right, mould_top]
    behaviors: [touch]
  water:
    shape: {box: {min: [-0.6, 0], max: [0.6, 0.3]}}
    interacts_with: [water, resin, tank]
    behaviors: [gravity, water]
  tank:
    shape: {box: {min: [-0.6, 0], max: [0.6, 1.4]}, hollow: true, layers: 2, open_top: true}
    boundary: true
