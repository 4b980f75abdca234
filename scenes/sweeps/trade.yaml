# The speed/accuracy trade (issue 18 item 2, docs/trade.md): cone mode over each trade axis
# alone (the others at their defaults) and ray mode at 1 to 1,024 spp, against ray mode at
# 4,096 spp; time, counters and errors (relative RMSE, mean absolute error, per channel,
# FLIP). Scenes without board params: six_spheres and SPD teapot and balls made diffuse
# (Ks 0, black background: tools/bench/diffuse_spd.py). trade_boards.yaml has the same
# axes for figure2, figure3 and glass with plain grey boards.
#   .venv/bin/python tools/bench/trade_suite.py            # both specs, the plots and the table (docs/trade.md)
#   .venv/bin/python -m conetrace.sweep run scenes/sweeps/trade.yaml
#   .venv/bin/python -m conetrace.sweep plot scenes/sweeps/trade.yaml --pareto -o trade.png
#   .venv/bin/python -m conetrace.sweep speedup scenes/sweeps/trade.yaml
scenes:
  - ../six_spheres.json
  - {generate: [../../tools/bench/diffuse_spd.py, teapot], format: nff}
  - {generate: [../../tools/bench/diffuse_spd.py, balls], format: nff}
options:
  res: 64x64
  max_rays: 4611686018427387904  # past the guard against renders of hours asked by mistake (glass at 256x256)
axes:
  - {coverage: [exact, approx]}
  - {hitlist: [4, 8, 16, 32, 64]}
  - {composite: [mask, scalar]}
  - {footprint: [paper, equal-area, half-pixel]}
  - {accel: [brute, embree-box, embree-fatray, auto]}
  - {driver: [auto, pixel, warnock]}
  - {driver: [warnock], warnock_min_block: [1, 2, 4, 8, 16]}
  - {ray_precision: [exact, float]}
  - {bounces: [0, 1, 2, 4]}
  - {bounces: [4], min_contribution: [0.0, 0.01, 0.1]}
  # Ray mode with the reference's light paths, so that its error converges to 0.
  - {mode: [ray], bounces: [4], min_contribution: [0.0], spp: {from: 1, to: 1024, factor: 2}}
# Every axis named, at its default or the reference's value: one reference per scene.
reference: {mode: ray, spp: 4096, bounces: 4, min_contribution: 0.0, coverage: exact, hitlist: 32, composite: mask,
            footprint: paper, accel: auto, driver: auto, warnock_min_block: 4, ray_precision: exact}
time_limit: 600
