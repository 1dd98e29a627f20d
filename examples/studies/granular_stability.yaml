# Where the sand of the column collapse is stable: friction angle (20-40 degrees) against the Courant factor; the
# error is the runout's distance from the band's centre 3.0, relative (0.2: the band's edge). Coarse (d = 8 mm,
# 25 particles across the column's height) so that the map runs in a minute or two.
study:
  scene: granular_collapse_coarse.yaml
  mode: stability_map
  measure: granular_runout
  runout_set: column
  column_width: 0.1
  runout_reference: 3.0
  end: 1.5
  output: out/study_granular_stability
grid:
  grains.friction_angle: [20, 25, 30, 35, 40]
  cfl: [0.25, 0.5, 1.0, 2.0, 4.0]
