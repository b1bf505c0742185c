# beadmill example: two zirconia beads collide head-on at 2 m/s relative speed.
# contacts.csv then holds one row; its speeds give the restitution (0.9 here):
#   beadmill run examples/two_beads.yaml --out runs/two_beads
run: {duration_s: 1e-4, dt_s: 1e-8, gravity_m_s2: [0, 0, 0]}
interactions:
  default: {restitution: 0.9, friction: 0.2}
beads:
  list:
    - {position_m: [0, 0, 0],      velocity_m_s: [1, 0, 0],  diameter_mm: 2}
    - {position_m: [0.0021, 0, 0], velocity_m_s: [-1, 0, 0], diameter_mm: 2}
output: {contacts: true, trajectory: true, trajectory_interval_s: 5e-5}
