# A ball of radius 0.2 m seen by an orthographic camera 1 m high: its picture is a disc of that radius (test_render).
scene:
  dimensions: 3
  end: 0.001
  fps: 1000
  particle_spacing: 0.02
  output: {dir: out/render_ball_3d}
  render: {camera: {projection: orthographic, position: [0, 0, 5], target: [0, 0, 0], up: [0, 1, 0], height: 1.0}}
behaviors:
  still: {plugin: gravity, g: [0, 0, 0]}
sets:
  ball: {shape: {sphere: {center: [0, 0, 0], radius: 0.2}}, behaviors: [still]}
