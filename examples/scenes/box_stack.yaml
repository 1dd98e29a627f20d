# Three rigid boxes stacked on a floor (2D): 0.1 m cubes of wood (600 kg/m^3), brick (1800) and wood again, placed a
# hair apart and released under gravity. Contact is a spring-dashpot with Coulomb friction through the particles
# (plugins/rigid/README.md); the stack settles within a particle spacing of touching and stays for 10 s.
# Open out/box_stack/particles.pvd in ParaView; colour by set_index.
scene:
  dimensions: 2
  end: 10
  fps: 20
  particle_spacing: 0.01
  output: {dir: out/box_stack}
behaviors:
  gravity: {plugin: gravity, g: [0, -9.81]}
  wood: {plugin: rigid, rest_density: 600, friction: 0.5}
  brick: {plugin: rigid, rest_density: 1800, friction: 0.6}
sets:
  bottom:
    shape: {box: {min: [-0.05, 0.0], max: [0.05, 0.1]}}
    behaviors: [gravity, wood]
  middle:
    shape: {box: {min: [-0.04, 0.1005], max: [0.06, 0.2005]}}
    behaviors: [gravity, brick]
  top:
    shape: {box: {min: [-0.06, 0.201], max: [0.04, 0.301]}}
    behaviors: [gravity, wood]
  floor:
    shape: {box: {min: [-0.3, -0.03], max: [0.3, 0.0]}}
    boundary: true
