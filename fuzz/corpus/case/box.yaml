# beadmill example: zirconia beads poured into a box.
# The default case until the mill itself exists: 3000 beads of 2 mm, placed at
# random in the upper part of a 40 x 40 mm box, fall under gravity and settle.
#   beadmill run examples/box.yaml --out runs/box
# Every key is listed, with unit, default and range, by: beadmill help case
run:
  duration_s: 0.3         # simulated time, s: enough for the bed to settle
  dt_s: 1.1e-6            # time step, s (the seed's Table 1)
  seed: 1                 # random seed of the fill
  gravity_m_s2: [0, 0, -9.81]

contact:
  model: hertz-mindlin    # or linear
  impact_speed_m_s: 1.5   # fastest expected impact, for the time-step check

materials:
  zirconia:               # yttria-stabilised zirconia beads (seed Table 1)
    density_kg_m3: 6000
    youngs_modulus_pa: 21e9
    poisson_ratio: 0.30
  steel:                  # the box; same elasticity as the beads (as in the LIGGGHTS deck)
    density_kg_m3: 7900
    youngs_modulus_pa: 21e9
    poisson_ratio: 0.30

interactions:
  default:                # bead-bead: the seed's mu_i = 0.2; e = 0.8 is an assumption
    restitution: 0.8
    friction: 0.2
  zirconia-steel:         # bead-wall: the seed's mu_w = 0.25
    restitution: 0.8
    friction: 0.25

walls:
  planes:                 # normals point into the box
    - {name: floor, point_m: [0, 0, 0],     normal: [0, 0, 1],  material: steel}
    - {name: west,  point_m: [0, 0, 0],     normal: [1, 0, 0],  material: steel}
    - {name: east,  point_m: [0.04, 0, 0],  normal: [-1, 0, 0], material: steel}
    - {name: south, point_m: [0, 0, 0],     normal: [0, 1, 0],  material: steel}
    - {name: north, point_m: [0, 0.04, 0],  normal: [0, -1, 0], material: steel}

beads:
  material: zirconia
  diameter_mm: 2.0
  count: 3000             # random non-overlapping fill of the box below
  box_min_m: [0, 0, 0.004]
  box_max_m: [0.04, 0.04, 0.064]
  # explicit beads can be added too:
  # list:
  #   - {position_m: [0.02, 0.02, 0.07], velocity_m_s: [0, 0, -1], diameter_mm: 3}

output:
  interval_s: 0.01        # progress lines
  trajectory: true        # trajectory.csv, one frame per trajectory_interval_s
  trajectory_interval_s: 0.05
  contacts: false         # contacts.csv, one row per finished contact
