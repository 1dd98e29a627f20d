# The paper's figure 4: a running animal whose shape a fluid volume follows while the substance changes, sand
# (0-1.5 s) -> water (1.5-3.5 s) -> honey (after 3.5 s), so the substances' flow differences show. The animal is the
# glTF Fox's Run cycle (../shared/assets/fox; mesh CC0 by PixelMannen, rigging and animation CC-BY 4.0 by
# @tomkranis, glTF conversion by @AsoboStudio and @scurest; see the README's "Assets"), scaled to 1.55 m nose to
# tail and carried along the floor at 1 m/s. Control particles fill the mesh (a lattice in its bind pose, bound to
# the skin and posed by linear blend skinning each step; Thuerey et al. 2006: attraction with coverage switch-off,
# a velocity force, gravity shielding inside); the fluid starts in the posed shape and is kept out of the control
# particles' own lists (they take no volume).
# Densities are physical (dry sand 1600, water 1000, honey 1400 kg/m^3; honey's kinematic viscosity 5e-3 m^2/s).
# Output: out/galloping/particles.pvd, and skin_follow.csv (per frame, the share of the fluid within one support
# of the skin).
scene:
  dimensions: 3
  end: 5.0
  fps: 25
  particle_spacing: 0.025
  max_speed: 20
  output: {dir: out/galloping}
  render: {camera: {position: [5.5, 1.8, 2.6], target: [0.0, 0.3, 2.6], up: [0, 1, 0], fov: 55}}
behaviors:
  gravity: {plugin: gravity, g: [0, -9.81, 0]}
  follow: {plugin: control, attraction: 19.62, velocity_influence: 0.2, gravity_shielding: [0, -9.81, 0]}
  grains: {plugin: sand, rest_density: 1600, friction_angle: 30, shear_modulus: 1.0e5}
  sand: {plugin: fluid, rest_density: 1600, viscosity: 0, speed_of_sound: 30}
  water: {plugin: fluid, rest_density: 1000, viscosity: 1.0e-6, speed_of_sound: 30}
  honey: {plugin: fluid, rest_density: 1400, viscosity: 5.0e-3, speed_of_sound: 30}
sets:
  fox:
    shape: &fox {gltf: {file: ../../../shared/assets/fox/Fox.gltf, animation: Run, scale: 0.01, origin: [0, 0.03, 0]}}
    kinematic: {skin: true, offset: ["0", "0", "1.0 * t"]}
    overlaps: true
    behaviors: [follow]
    interacts_with: [fox]
  substance:
    shape: *fox
    behaviors:
      - gravity
      - {use: grains, weight: [[1.4, 1], [1.6, 0]]}
      - {use: sand, weight: [[1.4, 1], [1.6, 0]]}
      - {use: water, weight: [[1.4, 0], [1.6, 1], [3.4, 1], [3.6, 0]]}
      - {use: honey, weight: [[3.4, 0], [3.6, 1]], interpolation: smooth}
    interacts_with: [substance, floor]
  floor:
    shape: {box: {min: [-0.6, -0.05, -1.2], max: [0.6, 0, 6.4]}}
    boundary: true
