# beadmill study in minutes: the seed's study (minizeta-study.yaml) made small
# enough to try. The MiniZeta with 3 mm beads (8,500 of them, the cheapest of
# the seed's charges) at three agitator speeds, each run for a fixed 0.03 s
# (about half a revolution at 800 rpm, more at higher speeds). That is short:
# E_w is not yet steady at the low speeds, and the study says so; for figures,
# run minizeta-study.yaml (over an hour on 2 cores).
#   beadmill study examples/minizeta-quick-study.yaml
#   mpirun -n 2 beadmill study examples/minizeta-quick-study.yaml --threads 1
study:
  case: minizeta.yaml
  out: ../runs/quick-study
  set:
    beads.diameter_mm: 3.0
    run.dt_s: auto                  # 12 steps per contact at the fastest impact (e = 0.8)
    run.duration_s: 0.03
    run.max_duration_s: 0.03
    statistics.warmup_s: 0.01       # a fixed window: 0.01 to 0.03 s
    statistics.target_rel_error: 0
    output.vtk: false
  axes:
    agitator.speed_rpm: [800, 1200, 2400]
