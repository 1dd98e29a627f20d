# One run of the granular column collapse at 8 mm (25 particles across H0) for the granular_runout measure: its
# error is the normalised runout's distance from 3.0, relative; test_sand measures 2.91 at this resolution.
study:
  scene: ../../examples/studies/granular_collapse_coarse.yaml
  measure: granular_runout
  runout_set: column
  column_width: 0.1
  runout_reference: 3.0
  end: 1.5
grid:
  particle_spacing: [0.008]
