# A ball of particles at rest (no forces): its surface mesh against the sphere's volume and area (test_mesh.py).
scene:
  dimensions: 3
  end: 0.001
  fps: 1000
  particle_spacing: 0.01
  output: {dir: out/mesh_sphere_3d, mesh: {sets: [ball], format: [obj, vdb]}}
behaviors:
  still: {plugin: gravity, g: [0, 0, 0]}
sets:
  ball: {shape: {sphere: {center: [0, 0, 0], radius: 0.2}}, behaviors: [still]}
