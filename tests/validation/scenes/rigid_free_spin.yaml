# A free rigid brick, 0.1 x 0.2 x 0.3 m (three different principal moments), spinning at omega = (1, 2, 3) rad/s
# about its centre (0.05, 0.1, 0.15) and drifting at 0.1 m/s along x, with no forces: its angular momentum is
# constant while omega precesses (Euler's equations), and its kinetic energy is constant. max_dt is the step the
# contact bound set everywhere before rigid 1.1.0 (courant h / contact_speed = 0.25 x 0.02 / 20 s), so the figures
# compare the integrator at one step; without it the body, touching nothing, takes the host's CFL step (about 6e-3
# s), where its energy varied by 5.7e-6 over 10^4 steps.
scene:
  max_dt: 2.5e-4
  dimensions: 3
  end: 4
  fps: 10
  particle_spacing: 0.02
  output: {format: none}
behaviors:
  brick: {plugin: rigid, rest_density: 700}
sets:
  brick:
    shape: {box: {min: [0, 0, 0], max: [0.1, 0.2, 0.3]}}
    velocity: {expression: ["0.1 + 2 * (z - 0.15) - 3 * (y - 0.1)", "3 * (x - 0.05) - 1 * (z - 0.15)",
                            "1 * (y - 0.1) - 2 * (x - 0.05)"]}
    behaviors: [brick]
