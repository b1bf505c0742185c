# beadmill example: a horizontal disc mill whose agitator no analytic part can
# describe: three discs with four kidney-shaped slots each, on a plain shaft,
# in the MiniZeta's chamber. The discs come from an STL file written by
#   python3 examples/disc_mill_stl.py
# and turn with the agitator; the chamber and the shaft stay analytic.
#   beadmill run examples/disc-mill.yaml --out runs/disc-mill
# Every key, with unit, default and range: beadmill help case

run:
  duration_s: 0.05        # at least one revolution at 1200 rpm, then on until E_w is steady
  max_duration_s: 0.5
  dt_s: 1.1e-6
  seed: 1

contact:
  model: hertz-mindlin
  impact_speed_m_s: 5     # the discs' rims: 125.7 rad/s x 35 mm = 4.4 m/s

materials:
  zirconia: {density_kg_m3: 6000, youngs_modulus_pa: 21e9, poisson_ratio: 0.30}
  steel: {density_kg_m3: 7900, youngs_modulus_pa: 21e9, poisson_ratio: 0.30}

interactions:
  default: {restitution: 0.8, friction: 0.2}
  zirconia-steel: {restitution: 0.8, friction: 0.25}

chamber:
  diameter_mm: 85
  length_mm: 80
  material: steel

agitator:
  speed_rpm: 1200
  material: steel
  shaft_diameter_mm: 30   # the discs' bore (examples/disc_mill_stl.py)
  shaft_start_mm: 5
  shaft_end_mm: 80
  pin_rows: []            # no pins: the discs below stir
  discs: []               # (the analytic discs are plain; these have slots)

walls:
  meshes:
    - file: meshes/disc-mill/discs.stl
      name: discs
      unit: mm
      turning: true         # about the chamber's axis (x) at agitator.speed_rpm
      material: steel
      part: disc            # its collisions count as the discs'

slurry:
  density_kg_m3: 1029
  viscosity_pa_s: 1.1e-3

beads:
  material: zirconia
  diameter_mm: 2.0
  bulk_volume_cm3: 200
  region: mill

statistics:
  warmup_s: auto
  target_rel_error: 0.03

output:
  interval_s: 0.0005
