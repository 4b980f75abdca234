# Batch rendering (docs/sweeps.md, "Frames"): a 64-frame orbit around six_spheres at 512x512,
# one EXR per frame, each frame a row; frame 0 is the scene's own view. The run ends with the
# frames per second; `plot --x frame --y counters.candidates` shows what each view costs.
#   .venv/bin/python -m conetrace.sweep run scenes/sweeps/six_spheres_orbit.yaml
#   .venv/bin/python -m conetrace.sweep run scenes/sweeps/six_spheres_orbit.yaml --workers 2   # a Dask LocalCluster
scenes: [../six_spheres.json]
options:
  res: 512x512
frames:
  orbit: {center: [0, 0, 0.9], radius: 11, height: 1.7}
  count: 64
images: ../../out/six_spheres_orbit/frame_{frame:04d}.exr   # out/ at the top (git ignores it)
