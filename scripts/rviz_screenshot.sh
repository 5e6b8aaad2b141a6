#!/usr/bin/env bash
# Screenshot of rviz on the stepping stones (the README picture), on a virtual display (Xvfb):
# launches stepping_stones.launch rviz:=true under xvfb-run, waits (bounded) until perception has
# published terrain (and any other PMPC_SCREENSHOT_WAIT topic, and the sim clock has passed
# PMPC_SCREENSHOT_SIM_TIME) and rviz has mapped its window, lets rviz draw a few frames, grabs
# the screen with scrot and shuts the launch down.
#
#   scripts/rviz_screenshot.sh [OUTPUT.png] [extra roslaunch args, e.g. seed:=3]
#   PMPC_SETUP=/tmp/build_x/devel/setup.bash scripts/rviz_screenshot.sh   # another build
#   PMPC_SCREENSHOT_WAIT="/terrain/elevation /mpc/markers" PMPC_SCREENSHOT_SIM_TIME=4 \
#     scripts/rviz_screenshot.sh docs/rviz_stepping_stones.png controller:=true mode:=lockstep
#
# Needs xvfb, xauth and scrot (scripts/setup.sh installs them) and a build (`make build`).
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
output="$(realpath -m "${1:-$here/docs/rviz_stepping_stones.png}")"
shift || true
setup="${PMPC_SETUP:-$here/install/setup.bash}"
# Own master port, so the run never talks to another ROS master on this machine.
port="${PMPC_ROS_PORT:-$((11411 + RANDOM % 500))}"
timeout_s="${PMPC_SCREENSHOT_TIMEOUT:-180}"  # bound of every wait [s of wall time]
settle_s="${PMPC_SCREENSHOT_SETTLE:-8}"      # rviz draws after the first terrain [s]
size="${PMPC_SCREENSHOT_SIZE:-1400x900}"
topics="${PMPC_SCREENSHOT_WAIT:-/terrain/elevation}"  # each must have published once
sim_time="${PMPC_SCREENSHOT_SIM_TIME:-0}"              # and the clock passed this [s]

log() { echo "[rviz_screenshot] $*" >&2; }

for tool in xvfb-run xauth scrot xwininfo; do
  command -v "$tool" > /dev/null || { log "missing '$tool': run scripts/setup.sh"; exit 1; }
done
[[ -f "$setup" ]] || { log "no build at $setup: run 'make build' or set PMPC_SETUP"; exit 1; }
mkdir -p "$(dirname "$output")"

# Everything below runs inside the virtual display.
inner=$(cat << 'EOF'
set -eo pipefail
source "$PMPC_SETUP_FILE"
set -u
export ROS_MASTER_URI="http://localhost:$PMPC_PORT"
export LIBGL_ALWAYS_SOFTWARE=1  # Mesa's llvmpipe: no GPU on a virtual display
log() { echo "[rviz_screenshot] $*" >&2; }
roslaunch -p "$PMPC_PORT" perceptive_mpc stepping_stones.launch rviz:=true $PMPC_ARGS \
  > "$PMPC_LOG" 2>&1 &
launch=$!
stop() { kill -INT "$launch" 2> /dev/null || true; wait "$launch" 2> /dev/null || true; }
trap stop EXIT
deadline=$((SECONDS + PMPC_TIMEOUT))
for topic in $PMPC_TOPICS; do
  log "waiting for $topic (at most ${PMPC_TIMEOUT} s in all)"
  until timeout 10 rostopic echo -n 1 --noarr "$topic" > /dev/null 2>&1; do
    kill -0 "$launch" 2> /dev/null || { log "roslaunch ended early, see $PMPC_LOG"; exit 1; }
    ((SECONDS < deadline)) || { log "no $topic within ${PMPC_TIMEOUT} s, see $PMPC_LOG"; exit 1; }
  done
done
log "waiting for sim time ${PMPC_SIM_TIME} s (+ clock_offset 1 s)"
until [[ "$(timeout 10 rostopic echo -n 1 /clock/clock/secs 2> /dev/null | head -1)" -gt \
         "${PMPC_SIM_TIME%.*}" ]] 2> /dev/null; do
  ((SECONDS < deadline)) || { log "sim time stuck, see $PMPC_LOG"; exit 1; }
done
log "waiting for the rviz window"
until xwininfo -root -tree | grep -qi 'rviz'; do
  ((SECONDS < deadline)) || { log "no rviz window within ${PMPC_TIMEOUT} s"; exit 1; }
  sleep 1
done
# Settling time for rviz to load the meshes and draw (a picture, not a synchronization).
sleep "$PMPC_SETTLE"
scrot --overwrite "$PMPC_OUTPUT"
log "wrote $PMPC_OUTPUT"
EOF
)

log="$(mktemp /tmp/rviz_screenshot.XXXXXX.log)"
PMPC_SETUP_FILE="$setup" PMPC_PORT="$port" PMPC_ARGS="$*" PMPC_LOG="$log" \
  PMPC_TOPICS="$topics" PMPC_SIM_TIME="$sim_time" \
  PMPC_TIMEOUT="$timeout_s" PMPC_SETTLE="$settle_s" PMPC_OUTPUT="$output" \
  xvfb-run -a -s "-screen 0 ${size}x24 +extension GLX +render -noreset" bash -c "$inner"
log "roslaunch output: $log"
