# The paper's figure 8: a dancer in a skirt that holds red paint. The dancer is a procedural body of kinematic
# particles, spinning at 6 rad/s (about one turn a second) about its vertical axis and swaying 5 cm from side to side; the skirt is a tube of
# cotton (cloth, 0.15 kg/m^2) whose waistband turns with the body, so it flares out as it spins; every skirt
# particle is also a control particle (Thuerey et al. 2006) that pulls paint onto it and shields it from gravity;
# paint is emitted over the whole skirt surface (at most 1000 particles/s, only where the skirt is bare), so the
# skirt stays covered as paint splashes off onto the floor. Paint and skirt keep out of each other's neighbor lists
# (interacts_with), so the control particles take no volume and the paint's pressure does not push the cloth; the
# paint does see the body and the floor.
scene:
  dimensions: 3
  end: 3.0
  fps: 25
  particle_spacing: 0.02
  output: {dir: out/dress}
  render: {camera: {position: [1.3, 1.2, 1.6], target: [0.0, 0.6, 0.0], up: [0, 1, 0], fov: 40}}
behaviors:
  gravity: {plugin: gravity, g: [0, -9.81, 0]}
  cotton: {plugin: cloth, stretch_stiffness: 1000, bend_stiffness: 1.0e-5, rest_density: 7.5, air_drag: 1}
  hold: {plugin: control, attraction: 19.62, velocity_influence: 0.5, gravity_shielding: [0, -9.81, 0]}
  paint: {plugin: fluid, rest_density: 1200, viscosity: 1.0e-4}
sets:
  body:
    shape: {box: {min: [-0.08, 0.5, -0.06], max: [0.08, 1.3, 0.06]}}
    kinematic: {center: [0, 0, 0], axis: [0, 1, 0], angle: "6 * t", offset: ["0.05 * sin(4 * t)", "0", "0"]}
  skirt:
    shape: {tube: {center: [0, 0.55, 0], axis: [0, 1, 0], radius: 0.14, height: 0.3}}
    kinematic: {center: [0, 0, 0], axis: [0, 1, 0], angle: "6 * t", offset: ["0.05 * sin(4 * t)", "0", "0"],
                box: {min: [-1, 0.84, -1], max: [1, 1, 1]}}
    behaviors: [gravity, cotton, hold]
    interacts_with: [skirt, body]
  paint:
    emit: {from: skirt, rate: 1000, start: 0.2}
    behaviors: [gravity, paint]
    interacts_with: [paint, body, floor]
  floor:
    shape: {box: {min: [-0.7, -0.06, -0.7], max: [0.7, 0, 0.7]}}
    boundary: true
