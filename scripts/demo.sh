#!/usr/bin/env bash
# `make demo`: ANYmal C crosses the stepping stones (stepping_stones.launch with controller_node),
# with rviz when a display exists (lockstep unless DEMO_MODE=realtime), headless otherwise, and prints a short summary at the end
# (distance, steps, missteps, MPC timing) from the JSON controller_node writes on shutdown.
#
#   scripts/demo.sh                         # after `make build`
#   DEMO_DURATION=30 DEMO_SEED=3 scripts/demo.sh
#   DEMO_ARGS="gait:=dynamic_walk speed:=0.3" scripts/demo.sh
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
setup="${PMPC_SETUP:-$here/install/setup.bash}"
cache="${PMPC_CACHE_DIR:-$HOME/.cache/perceptive_mpc}"
# The launch ends when the scenario's operator is done (2 s after the end of the course);
# DEMO_DURATION only caps the sim time (default: the scenario's own limit, 39.5 s).
duration="${DEMO_DURATION:-40}"  # [s of sim time]
# Seed 4: the lockstep launch crosses the whole 5.675 m course with no misstep (so do seeds 0, 1,
# 2, 5 and 9 with the scenario's course holding; 3, 6, 7, 8 fall; test/ros/stepping_stones_walk.test).
seed="${DEMO_SEED:-4}"
port="${PMPC_ROS_PORT:-$((11411 + RANDOM % 500))}"
summary="$(mktemp /tmp/pmpc_demo_summary.XXXXXX.json)"
log() { echo "[demo] $*" >&2; }

[[ -f "$setup" ]] || { log "no build at $setup: run 'make build'"; exit 1; }
set +u
# shellcheck disable=SC1090
source "$setup"
set -u
export ROS_PACKAGE_PATH="${ROS_PACKAGE_PATH:-}:$cache/example-robot-data-6.0.0"
export ROS_MASTER_URI="http://localhost:$port"

controller=true
if ! catkin_find --first-only perceptive_mpc controller_node > /dev/null 2>&1; then
  # pmpc_control without LocomotionController: show the world with the robot standing.
  controller=false
  log "controller_node is not built: the robot only stands (sim_node's fallback)"
fi
# Lockstep by default, also with rviz: on this 2-core class of machine the real-time MPC (15 ms
# median next to rviz's software rendering) misses most 10 ms updates and the robot fell 2.8 s in
# (seed 4, xvfb-run, session 5). Lockstep runs slower than real time but is the deterministic run
# the rostest checks. DEMO_MODE=realtime for the real-time stack.
mode="${DEMO_MODE:-lockstep}"
[[ "$mode" == lockstep || "$mode" == realtime ]] || { log "DEMO_MODE must be lockstep or realtime, not '$mode'"; exit 2; }
if [[ "$controller" == false ]]; then
  mode=realtime  # sim_node's standing fallback has no controller to step in lockstep with
fi
rviz=false
[[ -n "${DISPLAY:-}" ]] && rviz=true
view=(rviz:="$rviz" mode:="$mode")
log "display '${DISPLAY:-}': rviz $rviz, $mode, at most $duration s of sim time"
rc=0
# shellcheck disable=SC2086
roslaunch -p "$port" perceptive_mpc stepping_stones.launch controller:="$controller" seed:="$seed" \
  duration:="$duration" exit_when_done:=true summary_file:="$summary" "${view[@]}" ${DEMO_ARGS:-} \
  || rc=$?

if [[ "$controller" == false ]]; then
  log "no controller, no walking summary (roslaunch exit $rc)"
  exit "$rc"
fi
if [[ ! -s "$summary" ]]; then
  log "controller_node wrote no summary (roslaunch exit $rc)"
  exit 1
fi
/usr/bin/python3 - "$summary" << 'PY'
import json, sys
s = json.load(open(sys.argv[1]))
mpc = s.get("mpc_ms", {})
if "goal_distance_m" in s:
    reached = s.get("goal_reached_s")
    print("demo summary: {sc} seed {seed}: {res}, {d:.2f} m forward in {t:.1f} s of sim time, "
          "{st} steps, {ms} missteps (as pmpc scenario counts them){fell}".format(
              sc=s["scenario"], seed=s["seed"], d=s["distance_m"], t=s["sim_time_s"],
              res=("crossed the %.3f m course at %.1f s" % (s["goal_distance_m"], reached))
              if reached is not None else ("did NOT reach the end of the %.3f m course"
                                           % s["goal_distance_m"]),
              st=s["scenario_steps"], ms=s["scenario_missteps"],
              fell=", FELL after %.1f s" % s["fall_time_s"] if s["fell"] else ""))
else:
    print("demo summary: {d:.2f} m forward in {t:.1f} s of sim time, {st} steps, {ms} missteps "
          "({ck} checked against their planned regions){fell}".format(
              d=s["distance_m"], t=s["sim_time_s"], st=s["steps"], ms=s["missteps"],
              ck=s["checked_steps"], fell=", FELL after %.1f s" % s["fall_time_s"] if s["fell"] else ""))
print("MPC: {n} updates, {f} failed, {late} late; update median {med:.1f} ms, p99 {p99:.1f} ms, "
      "max {mx:.1f} ms; WBC tick median {w:.2f} ms".format(
          n=s["mpc_updates"], f=s["mpc_failures"], late=s["mpc_late"], med=mpc.get("median_ms", 0),
          p99=mpc.get("p99_ms", 0), mx=mpc.get("max_ms", 0), w=s["tick_ms"].get("median_ms", 0)))
print(json.dumps(s))
PY
