# expect: grid_extent_too_large.yaml:13:12: error: the sets span 1e+05 m along x (set 'near' from 0 m to set 'far' at 1e+05 m), more than the neighbor grid addresses: 2097150 cells of the support radius 0.002 m, 4194 m; bring the sets closer or raise particle_spacing
scene:
  dimensions: 3
  end: 0.1
  particle_spacing: 0.001
behaviors:
  water: {plugin: fluid, rest_density: 1000, viscosity: 1.0e-6}
sets:
  near:
    shape: {box: {min: [0, 0, 0], max: [0.005, 0.005, 0.005]}}
    behaviors: [water]
  far:   # 100 km away, typed for 0.1 m: more support radii than the neighbor grid addresses
    shape: {box: {min: [100000, 0, 0], max: [100000.005, 0.005, 0.005]}}
    behaviors: [water]
