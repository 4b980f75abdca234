# The coverage method by footprint on six_spheres (docs/sweeps.md): the error of each
# against ray mode at 256 samples per pixel, and what each costs in coverage evaluations.
#   .venv/bin/python -m conetrace.sweep run scenes/sweeps/footprint_coverage.yaml
#   .venv/bin/python -m conetrace.sweep plot scenes/sweeps/footprint_coverage.yaml --x footprint --y rel_rmse \
#       --hue coverage --title "six_spheres 128x128: error against ray mode, 256 spp" -o docs/sweeps/footprint_coverage.png
scenes: [../six_spheres.json]
options:
  res: 128x128
  accel: brute
axes:
  footprint: [paper, equal-area, half-pixel]
  coverage: [exact, approx]
reference: {mode: ray, spp: 256, footprint: paper, coverage: exact}
