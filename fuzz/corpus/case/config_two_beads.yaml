# beadmill effective configuration
# version: 0.1.0  git: 16e94cfbd166-dirty
# source: examples/two_beads.yaml
# --set output.pictures=false
# --set output.vtk=false
run:
  duration_s: 0.0001                       # s; simulated time; with statistics.target_rel_error, the least a run goes
  max_duration_s: 0                        # s; with statistics.target_rel_error: the most a run goes on until E_w is steady and that precise
  min_revolutions: 0                       # rev; the least a run goes in agitator revolutions (after agitator.ramp_s), when longer than run.duration_s: a mill's start-up lasts some revolutions at any speed
  dt_s: 1e-08                              # s; time step (seed Table 1: 1.1e-6); auto = the shortest contact at the fastest expected impact over the steps that keep e within 0.01 (docs/model.md)
  seed: 1                                  # random seed for fills and velocities
  threads: 0                               # OpenMP threads, 0 = OpenMP default
  gravity_m_s2: [0, 0, 0]                  # m/s2; gravity vector
contact:
  model: hertz-mindlin                     # normal/tangential contact law
  linear_stiffness_n_m: 0                  # N/m; linear model k_n; 0 = derived per contact from Hertz at contact.impact_speed_m_s
  linear_tangential_ratio: 0.2857142857142857   # k_t/k_n of the linear model
  impact_speed_m_s: 0                      # m/s; fastest expected impact speed for the time-step check; 0 = estimated
  max_overlap_fraction: 0.2                # stop the run when an overlap exceeds this fraction of the smaller radius
neighbor:
  skin_m: 0                                # m; Verlet skin; 0 = 0.15 x smallest bead diameter
materials:   # a mapping NAME -> properties (NAME: letters, digits, _); replaces the default list; each property is optional
  zirconia:
    density_kg_m3: 6000                    # kg/m3; density
    youngs_modulus_pa: 2.1e+10             # Pa; Young's modulus E
    poisson_ratio: 0.3                     # Poisson ratio
interactions:   # "default" -> the pair not listed; "A-B" (two material names, A-A allowed) -> that pair, its properties defaulting to those of "default"
  default:
    restitution: 0.9                       # coefficient of restitution e
    friction: 0.2                          # Coulomb sliding friction mu
    rolling_friction: 0                    # rolling resistance mu_r (torque mu_r R* F_n); 0 = off
walls:
  planes: []   # a list of plane walls
  meshes: []   # a list of walls made of STL triangle meshes, still or turning with the agitator
chamber:
  enabled: false                           # simulate the mill: a horizontal cylinder chamber with two lids, and the agitator (shaft, pins, discs) turning inside it
  diameter_mm: 85                          # mm; inner diameter (seed: NETZSCH MiniZeta)
  length_mm: 80                            # mm; length, lid to lid
  origin_m: [0, 0, 0]                      # m; centre of the front lid
  axis: [1, 0, 0]                          # axis direction, front lid to back lid, any length > 0; angles go from e1 (+y made perpendicular to it, +z when it is along y) towards e2 = axis x e1
  material: "zirconia"                     # material of the chamber wall and lids
  walls: analytic                          # analytic: the cylinder wall and the two lids are walls; none: they are not (meshes bound the beads), while the chamber's sizes still set the frame, the slurry's flow and the fill
agitator:
  speed_rpm: 1200                          # rpm; agitator speed, right-handed about chamber.axis
  ramp_s: 0                                # s; linear ramp-up from rest to agitator.speed_rpm; 0 = full speed at once
  material: "zirconia"                     # material of the shaft, pins and discs
  walls: analytic                          # analytic: the shaft, pins and discs are walls; none: they are not (turning meshes stand in for them), while their sizes still set the slurry's flow
  shaft_diameter_mm: 50                    # mm; shaft diameter, below chamber.diameter_mm
  shaft_start_mm: 13                       # mm; front face of the shaft, from the front lid (the front gap)
  shaft_end_mm: 80                         # mm; back end of the shaft, from the front lid; at most chamber.length_mm
  pin_diameter_mm: 6                       # mm; diameter of the cylindrical pins
  pin_reach_mm: 37                         # mm; radius of the pins' flat tips: above the shaft radius, below the chamber radius
  pin_rows:   # rows of radial pins on the shaft
    - axial_mm: 30                         # mm; distance of the pins' axes from the front lid, within the shaft
      count: 3                             # pins in the row, equally spaced around
      angle_deg: 0                         # deg; angle of the first pin around the axis, from e1 towards e2 (bm_mill_def)
    - axial_mm: 50                         # mm; distance of the pins' axes from the front lid, within the shaft
      count: 3                             # pins in the row, equally spaced around
      angle_deg: 60                        # deg; angle of the first pin around the axis, from e1 towards e2 (bm_mill_def)
    - axial_mm: 70                         # mm; distance of the pins' axes from the front lid, within the shaft
      count: 3                             # pins in the row, equally spaced around
      angle_deg: 120                       # deg; angle of the first pin around the axis, from e1 towards e2 (bm_mill_def)
  discs: []   # solid coaxial discs on the shaft
slurry:
  enabled: false                           # simulate the slurry around the beads: drag and buoyancy on every bead
  density_kg_m3: 1029                      # kg/m3; slurry density rho_s (seed Table 1)
  viscosity_pa_s: 0.0011                   # Pa s; dynamic viscosity of the slurry (seed Table 1)
  field: couette                           # circular flow of the slurry: Couette between shaft and wall (seed Eq. 6), at rest, or turning with the agitator
  lid_layer_mm: 5                          # mm; the circular flow falls linearly to zero at each lid over this length (an assumption)
  flow_rate_l_min: 0                       # l/min; axial through-flow of the recirculation, added as a uniform axial velocity Q / free cross-section
  drag_law: seed                           # seed: C_d = 23.5/Re + 4.6/sqrt(Re) + 0.3 (Eq. 4); schiller-naumann: 24/Re (1 + 0.15 Re^0.687)
  buoyancy: true                           # buoyancy -rho_s V g (seed Eq. 7)
  pressure_gradient: false                 # the force V rho_s (u.grad)u of the rotating slurry, which pushes beads inward (beyond the seed)
  solids_mass_fraction: 0.05               # mass fraction of powder in the slurry (seed: 5.0 wt.%); with the slurry volume (free volume less the beads' own) it gives the sample mass W of E_w
  sample_mass_g: 0                         # g; the powder sample's mass W in the mill, given directly
probes:
  wall_bins: 0                             # bins of the bottom line along the chamber wall and of the front lid's radial line
  lines: []   # probe lines: mean bead velocities binned along each (probe_lines.csv)
  boxes: []   # probe boxes: mean bead velocities inside each (probe_boxes.csv)
statistics:
  warmup_s: auto                           # s; simulated time left out of E_w, torque and spectra (whole output.interval_s); auto = found from the run's E_w series (MSER-5, docs/model.md)
  target_rel_error: 0                      # go on past run.duration_s until E_w is steady with this relative standard error (e.g. 0.03), up to run.max_duration_s
  min_impact_energy_J: 0                   # J; collisions with a smaller impact energy 1/2 m v^2 are not counted in E_w, the collision counts and rates (the stress-energy threshold; the spectra keep them)
beads:
  material: "zirconia"                     # material of filled beads, and the default for listed beads
  diameter_mm: 2                           # mm; diameter of filled beads, and the default for listed beads
  sizes: []   # a mixture of bead sizes by volume; when given, beads.diameter_mm is not used for the fill (listed beads still default to it)
  count: 0                                 # beads to fill into beads.region, clear of each other and of every wall; 0 = from beads.bulk_volume_cm3
  bulk_volume_cm3: 0                       # cm3; bulk volume of the fill when beads.count is 0: round(V phi / V_bead) beads, phi = beads.packing_fraction; 0 = no fill
  packing_fraction: 0.6                    # packing fraction phi of beads.bulk_volume_cm3
  region: box                              # where the fill goes: box = at random in the box below; mill = the lowest sites of a jittered lattice in the mill's free volume
  box_min_m: [0, 0, 0]                     # m; fill box, low corner (beads.region: box)
  box_max_m: [0, 0, 0]                     # m; fill box, high corner (beads.region: box)
  speed_m_s: 0                             # m/s; initial speed of filled beads, random directions
  list:   # explicitly placed beads; keys: position_m (m), velocity_m_s (m/s), angular_velocity_rad_s (rad/s), diameter_mm (mm), material
    - {position_m: [0, 0, 0], velocity_m_s: [1, 0, 0], angular_velocity_rad_s: [0, 0, 0], diameter_mm: 2, material: "zirconia"}
    - {position_m: [0.0021, 0, 0], velocity_m_s: [-1, 0, 0], angular_velocity_rad_s: [0, 0, 0], diameter_mm: 2, material: "zirconia"}
output:
  interval_s: 1e-06                        # s; progress interval and sample interval of the statistics (one timeseries.csv row each)
  trajectory: true                         # write trajectory.csv
  trajectory_interval_s: 5e-05             # s; trajectory frame interval
  contacts: true                           # write contacts.csv: one row per collision event (contact), written when it ends
  checkpoint_interval_s: 0                 # s; write checkpoint.bin this often (and always when the run stops), for --restart
  pictures: false                          # write the pictures when the run ends, in output.picture_formats: front and bottom views and side section coloured by speed, probe profiles, E_w and power, spectra, (axial, r) field maps (beadmill plot DIR remakes them)
  picture_formats: [png]                   # the pictures' formats, one or more of png, svg, pdf (SVG and PDF are vector pictures; beadmill plot DIR --format overrides)
  vtk: false                               # write ParaView frames: vtk/beads_NNNN.vtp and vtk/agitator_NNNN.vtp, listed in beads.pvd, and vtk/chamber.vtp
  vtk_interval_s: 1e-05                    # s; ParaView frame interval
  probes: true                             # sample the probes ten times per output.interval_s in the measured window: probe_bottom.csv, probe_front.csv (the seed's camera lines), field.csv and field.vts
