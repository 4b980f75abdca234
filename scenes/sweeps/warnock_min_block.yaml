# Warnock's minimum block by resolution on six_spheres (docs/sweeps.md): the candidates
# tested per primary cone and the render time, best kept by repeats.
#   .venv/bin/python -m conetrace.sweep run scenes/sweeps/warnock_min_block.yaml --jobs 1
#   .venv/bin/python -m conetrace.sweep plot scenes/sweeps/warnock_min_block.yaml --x warnock_min_block \
#       --y counters.per_primary_cone.candidates --hue D.resolution --logx -o docs/sweeps/warnock_min_block.png
scenes: [../six_spheres.json]
options:
  warnock: true
  accel: brute
axes:
  D.resolution: [[64, 64], [128, 128], [256, 256], [512, 512]]
  warnock_min_block: {from: 1, to: 64, factor: 2}
repeats: 3
