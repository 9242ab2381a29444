# Sourced by the shell tests (tests/*/*_test.sh). Gives them:
#   $work        a scratch folder, removed on exit
#   bg_pids      background processes to end on exit: bg_pids+=($!)
#   fail MSG     prints MSG and the tail of each log left in $work, exits 1
#   within A B   true when the number A <= the number B
work=$(mktemp -d)
bg_pids=()
end_test() {
  for p in "${bg_pids[@]}"; do
    kill -CONT "$p" 2>/dev/null
    kill "$p" 2>/dev/null
  done
  wait 2>/dev/null
  rm -rf "$work"
}
trap end_test EXIT
fail() {
  echo "FAIL: $*"
  for f in "$work"/*.log "$work"/*.err "$work"/*.summary; do
    [ -f "$f" ] && { echo "--- $f"; tail -25 "$f"; }
  done
  exit 1
}
within() { awk -v a="$1" -v b="$2" 'BEGIN { exit !(a <= b) }'; }
# wait_until SECONDS CMD...: polls CMD every 50 ms until it succeeds (0) or SECONDS pass (1).
# Tests wait on a condition with a generous deadline, never on a fixed sleep.
wait_until() {
  local deadline=$((SECONDS + $1))
  shift
  until "$@"; do
    [ $SECONDS -ge $deadline ] && return 1
    sleep 0.05
  done
}
# rows_at_least FILE N: FILE has at least N lines.
rows_at_least() { [ -f "$1" ] && [ "$(wc -l <"$1")" -ge "$2" ]; }
