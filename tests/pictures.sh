# Sourced by the CLI tests that look at pictures (after their check()): a
# build without cairo draws none (beadmill --version says which), and the
# picture checks then check that none was written. With cairo, each PNG is
# decoded (tests/png_check.py): its size, not blank, the page's white corner.
#   pictures "FILES..." DESCRIPTION
PICTURES=0; "$BM" --version | grep -q '^pictures: PNG' && PICTURES=1
pictures() {
  local f all=1 none=1
  for f in $1; do if [ -s "$f" ]; then none=0; else all=0; fi; done
  if [ $PICTURES = 1 ]; then
    local png; png=$(for f in $1; do case $f in *.png) printf '%s ' "$f";; esac; done)
    check "[ $all = 1 ] && { [ -z \"$png\" ] || python3 '$(dirname "${BASH_SOURCE[0]}")/png_check.py' $png; }" "$2"
  else check "[ $none = 1 ]" "without cairo, no picture: $2"; fi
}
