# A tiny study for the tests: the MiniZeta with a small charge, 2 x 2
# conditions (2,200 and 1,300 beads), short runs with an auto warm-up and
# checkpoints for resume.
study:
  case: ../../examples/minizeta.yaml
  set:
    beads.bulk_volume_cm3: 30
    run.duration_s: 0.003           # at least; then on until E_w is steady within 5 %
    run.max_duration_s: 0.006       # (the runs that reach this end unsteady)
    statistics.warmup_s: auto
    statistics.target_rel_error: 0.05
    output.interval_s: 0.0001
    output.checkpoint_interval_s: 0.001
    output.pictures: false
    output.vtk: false
  axes:
    beads.diameter_mm: [2.5, 3.0]
    agitator.speed_rpm: [600, 1200]
