# beadmill study: what the bead size's effect on E_w at 1200 rpm rests on.
# The seed finds no distinct effect of the bead size on E_w; beadmill's
# default (Hertz-Mindlin, e = 0.8) gives E_w rising with the size. Each
# condition changes one thing against Table 2's 1200 rpm runs
# (examples/minizeta-study.yaml): the seed's contact law (a linear spring and
# dashpot, Eq. 1: k matched to Hertz per pair, or one K for every size), or
# the restitution (0.5 and 0.95, bead-bead and bead-wall).
# The restitution runs leave out 1.5 mm, the costliest size (its Table 2 run
# at 1200 rpm took 27 minutes; at e = 0.5 a contact needs 25 steps, not 12).
# The low-energy re-contacts need no run: study.csv gives every condition's
# shares of E_w above 1e-8 to 1e-4 J.
#   mpirun -n 2 beadmill study examples/minizeta-bead-size.yaml --threads 1
study:
  case: minizeta.yaml
  out: ../runs/minizeta-bead-size
  set:
    agitator.speed_rpm: 1200
    run.dt_s: auto                  # the steps per contact each law and e needs
    run.duration_s: 0.05
    run.min_revolutions: 3          # at least 3 turns at every speed: the 3 mm beads' E_w
                                    # settled only after 1 to 3 (0.3 s at 600, 0.075 s at 2400 rpm)
    run.max_duration_s: 0.6
    statistics.warmup_s: auto
    statistics.target_rel_error: 0.03
    output.checkpoint_interval_s: 0.01
    output.vtk: false
  conditions:
    - {beads.diameter_mm: 1.5, contact.model: linear}
    - {beads.diameter_mm: 2.0, contact.model: linear}
    - {beads.diameter_mm: 3.0, contact.model: linear}
    # the seed's one K for every size: the 2 mm bead-bead value of the line above
    # (Hertz's peak overlap at 5 m/s: k = m* v^2 / delta_max^2 = 1.125e6 N/m); not
    # at 1.5 mm: a given K is not softened for the settling (docs/studies.md)
    - {beads.diameter_mm: 2.0, contact.model: linear, contact.linear_stiffness_n_m: 1.125e6}
    - {beads.diameter_mm: 3.0, contact.model: linear, contact.linear_stiffness_n_m: 1.125e6}
    - {beads.diameter_mm: 2.0, interactions.default.restitution: 0.5, interactions.zirconia-steel.restitution: 0.5}
    - {beads.diameter_mm: 3.0, interactions.default.restitution: 0.5, interactions.zirconia-steel.restitution: 0.5}
    - {beads.diameter_mm: 2.0, interactions.default.restitution: 0.95, interactions.zirconia-steel.restitution: 0.95}
    - {beads.diameter_mm: 3.0, interactions.default.restitution: 0.95, interactions.zirconia-steel.restitution: 0.95}
