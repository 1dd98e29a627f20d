# Stability map of the oscillating plate (the scene: 10 particles across, support 1.5 d): Courant factor against Young's
# modulus. Runs that blow up are marked unstable with their diagnostic; a period more than 10 % off plate theory
# (for that modulus) is marked inaccurate. Two periods of the softest plate.
study:
  scene: ../scenes/oscillating_plate.yaml
  mode: stability_map
  measure: plate_period
  plate_length: 0.2
  plate_thickness: 0.02
  probe: [0.2, 0.0]
  end: 1.1
  threshold: 0.1
  output: out/study_plate_stability
grid:
  cfl: [0.25, 0.5, 1.0, 2.0]
  plate.youngs_modulus: [5.0e5, 2.0e6, 8.0e6]
