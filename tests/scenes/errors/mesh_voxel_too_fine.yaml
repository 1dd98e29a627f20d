# expect: mesh_voxel_too_fine.yaml:6:49: error: 'voxel' = 0.001 is out of range: expected a voxel edge in [0.1, radius / 1.5] particle spacings (OpenVDB skips spheres under 1.5 voxels; a finer voxel multiplies the mesh's memory and time by 1/voxel^2)
scene:
  dimensions: 3
  end: 1
  particle_spacing: 0.1
  output: {dir: out/x, mesh: {radius: 1, voxel: 0.001}}
behaviors:
  fall: {plugin: gravity}
sets:
  water: {shape: {box: {min: [0, 0, 0], max: [1, 1, 1]}}, behaviors: [fall]}
