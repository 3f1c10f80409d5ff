#!/bin/sh
# Runs a command with a virtual X display of its own: Debian's ParaView
# renders through X even offscreen. Xvfb starts on a free display number and
# the command runs once the server answers (xdpyinfo). If the command still
# loses its X connection, which a loaded 2-core machine showed now and then
# under xvfb-run, it runs once more on a fresh server, saying so; any other
# failure is the command's.
#
#   run_with_display.sh COMMAND [ARGS...]
set -u

serve_and_run() {
  display=$((100 + $$ % 300))
  tries=0
  while :; do
    while [ -e "/tmp/.X$display-lock" ] || [ -e "/tmp/.X11-unix/X$display" ]; do
      display=$((display + 1))
    done
    # -noreset: without it the server resets when its last client (the
    # xdpyinfo probe) leaves, and a client connecting then fails.
    Xvfb ":$display" -screen 0 1280x1024x24 -nolisten tcp -noreset >/dev/null 2>&1 &
    server=$!
    waited=0
    until DISPLAY=":$display" xdpyinfo >/dev/null 2>&1; do
      if ! kill -0 "$server" 2>/dev/null || [ "$waited" -ge 150 ]; then break; fi
      sleep 0.2
      waited=$((waited + 1))
    done
    if DISPLAY=":$display" xdpyinfo >/dev/null 2>&1; then break; fi
    kill "$server" 2>/dev/null
    tries=$((tries + 1))
    if [ "$tries" -ge 5 ]; then
      echo "run_with_display.sh: no X server would start" >&2
      return 1
    fi
    display=$((display + 1))  # taken by a server starting beside us
  done
  log=$(mktemp)
  DISPLAY=":$display" "$@" >"$log" 2>&1
  status=$?
  cat "$log"
  kill "$server" 2>/dev/null
  wait "$server" 2>/dev/null
  if [ "$status" -ne 0 ] && grep -q "bad X server connection" "$log"; then status=124; fi
  rm -f "$log"
  return "$status"
}

serve_and_run "$@"
status=$?
if [ "$status" -eq 124 ]; then
  echo "run_with_display.sh: the X connection was lost; running again on a fresh server" >&2
  serve_and_run "$@"
  status=$?
  [ "$status" -eq 124 ] && status=1
fi
exit "$status"
