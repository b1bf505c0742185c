# beadmill study: the seed's Table 2 in one command. Six agitator speeds
# times three bead sizes, 200 cm3 of zirconia beads in the seed's slurry
# (examples/minizeta.yaml), every run going on until its E_w is steady with
# a standard error of 3 %, each with the time step its contacts need.
#   beadmill study examples/minizeta-study.yaml                 # one machine
#   mpirun -n 2 beadmill study examples/minizeta-study.yaml --threads 1
#   beadmill study examples/minizeta-study.yaml --list          # what it will run
# Started again, it skips what finished and goes on from checkpoints.
study:
  case: minizeta.yaml
  out: ../runs/minizeta-study
  set:
    run.dt_s: auto                  # 12 steps per contact at the fastest impact (e = 0.8)
    run.duration_s: 0.05
    run.min_revolutions: 3          # at least 3 turns at every speed: the 3 mm beads' E_w
                                    # settled only after 1 to 3 (0.3 s at 600, 0.075 s at 2400 rpm)
    run.max_duration_s: 0.6
    statistics.warmup_s: auto       # the start-up found from each run (MSER-5)
    statistics.target_rel_error: 0.03
    output.checkpoint_interval_s: 0.01   # for resume
    output.vtk: false
  axes:
    beads.diameter_mm: [1.5, 2.0, 3.0]
    agitator.speed_rpm: [600, 800, 1000, 1200, 1800, 2400]
