# expect: usph: error: track_driver_on_request_channel.yaml:12:58: error: weight of 'water' in set 'block': driver 'fluid_kappa' is a channel that behavior 'fluid' allocates only on request (USPH_CHANNEL_ON_REQUEST), which cannot drive a track
scene:
  dimensions: 2
  end: 1
  particle_spacing: 0.1
behaviors:
  water: {plugin: fluid, pressure_solver: dfsph}
sets:
  block:
    shape: {box: {min: [0, 0], max: [1, 1]}}
    behaviors:
      - {use: water, weight: [[0, 1], [1, 0.5]], driver: fluid_kappa}
