# Sphereflake depth 1 to 5 by accelerator (docs/sweeps.md): the candidates each primary
# cone tests against the spheres in the scene, made by tools/sphereflake (SPD's balls).
#   .venv/bin/python -m conetrace.sweep run scenes/sweeps/sphereflake_accel.yaml
#   .venv/bin/python -m conetrace.sweep plot scenes/sweeps/sphereflake_accel.yaml --x scene.spheres \
#       --y counters.per_primary_cone.candidates --hue accel --logx --logy -o docs/sweeps/sphereflake_accel.png
scenes:
  - generate: [../../tools/sphereflake, "{depth}"]
    format: nff
options:
  res: 64x64
axes:
  G.depth: {from: 1, to: 5, step: 1}
  accel: [brute, embree-box, embree-fatray]
