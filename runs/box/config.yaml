# beadmill effective configuration
# version: 0.1.0  git: 5719cf8dd3df-dirty
# source: examples/box.yaml
# overrides: none
run:
  duration_s: 0.3                          # s; simulated time
  dt_s: 1.1e-06                            # s; time step (seed Table 1)
  seed: 1                                  # random seed for fills and velocities
  threads: 0                               # OpenMP threads, 0 = OpenMP default
  gravity_m_s2: [0, 0, -9.81]              # m/s2; gravity vector
contact:
  model: hertz-mindlin                     # normal/tangential contact law
  linear_stiffness_n_m: 0                  # N/m; linear model k_n; 0 = derived per contact from Hertz at contact.impact_speed_m_s
  linear_tangential_ratio: 0.2857142857142857   # k_t/k_n of the linear model
  impact_speed_m_s: 1.5                    # m/s; fastest expected impact speed for the time-step check; 0 = estimated
  max_overlap_fraction: 0.2                # stop the run when an overlap exceeds this fraction of the smaller radius
neighbor:
  skin_m: 0                                # m; Verlet skin; 0 = 0.15 x smallest bead diameter
materials:   # a mapping NAME -> properties (NAME: letters, digits, _); replaces the default list; each property is optional
  zirconia:
    density_kg_m3: 6000                    # kg/m3; density
    youngs_modulus_pa: 2.1e+10             # Pa; Young's modulus E
    poisson_ratio: 0.3                     # Poisson ratio
  steel:
    density_kg_m3: 7900                    # kg/m3; density
    youngs_modulus_pa: 2.1e+10             # Pa; Young's modulus E
    poisson_ratio: 0.3                     # Poisson ratio
interactions:   # "default" -> the pair not listed; "A-B" (two material names, A-A allowed) -> that pair, its properties defaulting to those of "default"
  default:
    restitution: 0.8                       # coefficient of restitution e
    friction: 0.2                          # Coulomb sliding friction mu
    rolling_friction: 0                    # rolling resistance mu_r (torque mu_r R* F_n); 0 = off
  zirconia-steel:
    restitution: 0.8                       # coefficient of restitution e
    friction: 0.25                         # Coulomb sliding friction mu
    rolling_friction: 0                    # rolling resistance mu_r (torque mu_r R* F_n); 0 = off
walls:
  planes:   # a list of plane walls
    - name: "floor"                        # wall name, unique; used in messages and outputs
      point_m: [0, 0, 0]                   # m; a point on the plane
      normal: [0, 0, 1]                    # normal, any length > 0; beads live on the side it points to
      material: "steel"                    # wall material
    - name: "west"                         # wall name, unique; used in messages and outputs
      point_m: [0, 0, 0]                   # m; a point on the plane
      normal: [1, 0, 0]                    # normal, any length > 0; beads live on the side it points to
      material: "steel"                    # wall material
    - name: "east"                         # wall name, unique; used in messages and outputs
      point_m: [0.04, 0, 0]                # m; a point on the plane
      normal: [-1, 0, 0]                   # normal, any length > 0; beads live on the side it points to
      material: "steel"                    # wall material
    - name: "south"                        # wall name, unique; used in messages and outputs
      point_m: [0, 0, 0]                   # m; a point on the plane
      normal: [0, 1, 0]                    # normal, any length > 0; beads live on the side it points to
      material: "steel"                    # wall material
    - name: "north"                        # wall name, unique; used in messages and outputs
      point_m: [0, 0.04, 0]                # m; a point on the plane
      normal: [0, -1, 0]                   # normal, any length > 0; beads live on the side it points to
      material: "steel"                    # wall material
beads:
  material: "zirconia"                     # material of filled beads, and the default for listed beads
  diameter_mm: 2                           # mm; diameter of filled beads, and the default for listed beads
  count: 3000                              # random non-overlapping fill of the box
  box_min_m: [0, 0, 0.004]                 # m; fill box, low corner
  box_max_m: [0.04, 0.04, 0.064]           # m; fill box, high corner
  speed_m_s: 0                             # m/s; initial speed of filled beads, random directions
  list: []   # explicitly placed beads; keys: position_m (m), velocity_m_s (m/s), angular_velocity_rad_s (rad/s), diameter_mm (mm), material
output:
  interval_s: 0.01                         # s; progress and sampling interval
  trajectory: true                         # write trajectory.csv
  trajectory_interval_s: 0.05              # s; trajectory frame interval
  contacts: false                          # write contacts.csv (one row per finished contact)
  checkpoint_interval_s: 0                 # s; write checkpoint.bin this often (and always when the run stops), for --restart
