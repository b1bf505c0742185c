# Sourced by the bench scripts: bench_history ROW... appends one row to
# bench/history.csv, the speed history (one row per measurement, per commit),
# so that a regression shows as a drop in the same benchmark's column. Columns:
#   date_utc, git (the commit measured; "-dirty" when the tree had changes),
#   machine (cores and CPU model), benchmark (what ran: case, beads, slurry),
#   threads, bead_steps_per_s (beadmill), liggghts_bead_steps_per_s and
#   ratio_to_liggghts (where LIGGGHTS ran beside it, else empty), script.
# HISTORY=/dev/null turns it off; HISTORY=FILE writes elsewhere.
BENCH_HISTORY=${HISTORY:-$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)/history.csv}
bench_history() { # benchmark threads bead_steps_per_s [liggghts ratio]
  local f=$BENCH_HISTORY git machine
  git=$(git rev-parse --short=12 HEAD 2>/dev/null || echo '?')
  [ -n "$(git status --porcelain --untracked-files=no 2>/dev/null)" ] && git="$git-dirty"
  machine="$(nproc) cores $(lscpu | sed -n 's/^Model name: *//p' | tr -d ',')"
  [ -s "$f" ] || [ "$f" = /dev/null ] ||
    echo "date_utc,git,machine,benchmark,threads,bead_steps_per_s,liggghts_bead_steps_per_s,ratio_to_liggghts,script" > "$f"
  echo "$(date -u '+%Y-%m-%dT%H:%MZ'),$git,$machine,$1,$2,$3,${4:-},${5:-},$(basename "$0")" >> "$f"
}
