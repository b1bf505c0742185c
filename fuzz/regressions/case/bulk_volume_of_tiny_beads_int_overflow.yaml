# beadmill example: the seed's mill, a NETZSCH MiniZeta (Gudin, Kano, Saito,
# section 3 and Tables 1-2; docs/model.md), at its reference condition:
# 200 cm3 of 2.0 mm zirconia beads, agitator at 1200 rpm, in the seed's slurry.
#   beadmill run examples/minizeta.yaml --out runs/minizeta
# The seed's other conditions are overrides of this file:
#   speeds:         --set iameters: --set beads.diameter_mm=1.5    (also 3.0; the bulk volume stays 200 cm3)
# Every key is listed, with unit, default and range, by: beadmill help case

run:
  duration_s: 0.05        # simulated time, s: at least one revolution of the agitator at 1200 rpm,
  max_duration_s: 0.5     # then on until E_w is steady (statistics below), at most 0.5 s
  dt_s: 1.1e-6            # time step, s (the seed's Table 1); auto: from the contact time
  seed: 1                 # random seed of the fill
  # gravity: the default [0, 0, -9.81] m/s2, across the chamber axis (+x)

contact:
  model: hertz-mindlin    # Hertz normal, Mindlin tangential (the seed's E and nu, Table 1)
  impact_speed_m_s: 5     # fastest expected impact, m/s, for the time-step check: about the
                          # pin tip speed at 1200 rpm (125.7 rad/s x 37 mm = 4.65 m/s)

materials:
  zirconia:               # yttria-stabilised zirconia beads (the seed's Table 1); first = default
    density_kg_m3: 6000
    youngs_modulus_pa: 21e9
    poisson_ratio: 0.30
  steel:                  # chamber and agitator: the beads' E and nu, as in the team's LIGGGHTS deck
    density_kg_m3: 7900
    youngs_modulus_pa: 21e9
    poisson_ratio: 0.30

interactions:
  default:                # bead-bead: the seed's mu_i = 0.2; e = 0.8 is an assumption (the
    restitution: 0.8      # seed gives none; the LIGGGHTS deck uses 0.8)
    friction: 0.2
  zirconia-steel:         # bead-wall: the seed's mu_w = 0.25
    restitution: 0.8
    friction: 0.25

chamber:                  # its presence turns the mill on (chamber.enabled: true)
  diameter_mm: 85         # inner diameter
  length_mm: 80           # lid to lid
  origin_m: [0, 0, 0]     # centre of the front lid (the transparent one in the seed)
  axis: [1, 0, 0]         # horizontal, front lid to back lid
  material: steel

agitator:
  speed_rpm: 1200         # the seed's speeds: 600, 800, 1000, 1200, 1800, 2400 (use --set)
  ramp_s: 0               # full speed from the start
  material: steel
  shaft_diameter_mm: 50   # a 50 mm cylinder ...
  shaft_start_mm: 13      # ... 13 mm clear of the front lid (the seed's front gap) ...
  shaft_end_mm: 80        # ... running to the back lid
  pin_diameter_mm: 6      # the seed gives nine cylindrical pins but not their size or layout:
  pin_reach_mm: 37        # ours are an assumption (6 mm pins, tips at radius 37 mm, 5.5 mm
  pin_rows:               # clear of the chamber wall), 3 rows x 3 pins, rows offset 60 deg
    - {axial_mm: 30, count: 3, angle_deg: 0}
    - {axial_mm: 50, count: 3, angle_deg: 60}
    - {axial_mm: 70, count: 3, angle_deg: 120}
  discs: []               # the MiniZeta has pins only

slurry:                   # the seed's slurry: 5 wt% gibbsite in water (Table 1); dry: --set slurry.enabled=false
  density_kg_m3: 1029
  viscosity_pa_s: 1.1e-3
  field: couette          # circular flow between shaft and wall (seed Eq. 6)
  lid_layer_mm: 5         # the flow falls to zero at the lids over 5 mm (an assumption)
  flow_rate_l_min: 0      # recirculation through the chamber (not simulated by the seed)
  drag_law: seed          # C_d = 23.5/Re + 4.6/sqrt(Re) + 0.3 (Eq. 4)
  buoyancy: true          # seed Eq. 7
  pressure_gradient: false  # beyond the seed: V rho_s (u.grad)u pushes beads inward
  solids_mass_fraction: 0.05  # 5 wt% powder: W = 0.05 x slurry mass in the chamber (about 10 g)

beads:
  material: zirconia
  diameter_mm: .02        # the seed's 1.5 and 3.0 mm: --set beads.diameter_mm=1.5
  count: 0                # 0: the number of beads comes from the bulk volume below
  bulk_volume_cm3: 200    # the seed's bead charge; at packing 0.6: about 28,600 beads of 2.0 mm
  packing_fraction: 0.6   # (68,000 of 1.5 mm, 8,500 of 3.0 mm)
  region: mill            # the lowest sites of a lattice in the chamber's free volume

statistics:
  warmup_s: auto          # the start-up left out of E_w, torque, spectra: found from the run (MSER-5)
  target_rel_error: 0.03  # go on until E_w is steady with a standard error of 3 %

output:
  interval_s: 0.0005      # one timeseries.csv row (and E_w sample) per 0.5 ms
  trajectory: false       # trajectory.csv: large at this many beads
  contacts: false         # contacts.csv: one row per collision event, very large here
