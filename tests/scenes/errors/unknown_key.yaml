# expect: unknown_key.yaml:4:3: error: unknown key 'partcle_spacing' in 'scene'; did you mean 'particle_spacing'? (expected one of: dimensions, end, fps, particle_spacing, support_factor, kernel, max_dt, min_dt, cfl, max_speed, max_rejected_share, max_particles, periodic, output, render, plugin_paths)
scene:
  dimensions: 2
  partcle_spacing: 0.1
  end: 1
sets:
  block:
    shape: {box: {min: [0, 0], max: [1, 1]}}
