# The granular column collapse (a = 2) over resolution against wall time: the normalised runout's distance from
# the experimental band's centre, 3.0 (Lube et al. 2005: 2.4, Lajeunesse et al. 2005: 3.6), relative to it. The
# band's half-width is 0.2 in these units: a run under 0.2 is inside the band.
study:
  scene: ../scenes/granular_collapse.yaml
  mode: pareto
  measure: granular_runout
  runout_set: column
  column_width: 0.1
  runout_reference: 3.0
  end: 1.5
  output: out/study_granular_resolution
grid:
  particle_spacing: [0.016, 0.0125, 0.01, 0.008, 0.0057, 0.004]
