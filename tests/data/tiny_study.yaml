# A tiny study for the tests: the MiniZeta with a small charge, 2 x 2
# conditions (2,200 and 1,300 beads), short runs with an auto warm-up and
# checkpoints for resume.
study:
  case: ../../examples/minizeta.yaml
  set:
    beads.bulk_volume_cm3: 30
    run.duration_s: 0.004
    statistics.warmup_s: auto
    output.interval_s: 0.0001
    output.checkpoint_interval_s: 0.001
    output.pictures: false
    output.vtk: false
  axes:
    beads.diameter_mm: [2.5, 3.0]
    agitator.speed_rpm: [600, 1200]
