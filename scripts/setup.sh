#!/usr/bin/env bash
# One-command setup for perceptive_mpc: Debian packages + the ANYmal C description.
# Idempotent: reruns only do what is missing. Never installs into any Python.
#
#   scripts/setup.sh            # everything
#   PMPC_CACHE_DIR=/somewhere scripts/setup.sh
set -euo pipefail

CACHE_DIR="${PMPC_CACHE_DIR:-$HOME/.cache/perceptive_mpc}"
ROBOT_DATA_VERSION="6.0.0"
ROBOT_DATA_DIR="$CACHE_DIR/example-robot-data-$ROBOT_DATA_VERSION"
DESCRIPTION="robots/anymal_c_simple_description"

log() { echo "[setup] $*" >&2; }

# ---------------------------------------------------------------- Debian packages
PACKAGES=(
  build-essential cmake pkg-config ccache clang-format git unzip ca-certificates
  # catkin + colcon against Debian's ROS 1 (the Debian python3, not a pyenv one)
  catkin python3-catkin-pkg python3-empy python3-nose python3-pip
  colcon python3-colcon-ros python3-colcon-cmake python3-colcon-test-result
  python3-colcon-package-selection python3-colcon-parallel-executor python3-colcon-output
  python3-colcon-library-path python3-colcon-metadata python3-colcon-defaults
  python3-colcon-bash python3-colcon-recursive-crawl python3-colcon-pkg-config
  ros-cmake-modules
  # libraries
  libeigen3-dev liburdfdom-dev liburdfdom-headers-dev libyaml-cpp-dev nlohmann-json3-dev
  libsuitesparse-dev libode-dev
  # simulation: PNG heightmaps for pmpc_sim (libpng, private to sim_ode/src/gray_png.cpp)
  libpng-dev
  # perception: connected components, contours, PNG terrains (OpenCV); point clouds, RANSAC (PCL)
  libopencv-dev libpcl-dev
  # tests
  libgtest-dev googletest
  # ROS 1 (Debian's packages): roscpp + message headers and definitions, tf2, rosbag, PCL
  # conversions, launch/master/rostest, robot_state_publisher and rviz for src/nodes + launch/
  libroscpp-dev ros-message-generation ros-message-runtime libros-rosgraph-msgs-dev
  libstd-msgs-dev libgeometry-msgs-dev libsensor-msgs-dev libnav-msgs-dev libvisualization-msgs-dev
  ros-std-msgs ros-geometry-msgs ros-sensor-msgs ros-nav-msgs ros-visualization-msgs ros-tf2-msgs
  libtf2-ros-dev librosbag-dev python3-rosbag libpcl-conversions-dev libstd-srvs-dev
  python3-roslaunch python3-rosmaster rosout librostest-dev python3-rostest
  python3-rostopic python3-rosnode ros-robot-state-publisher rviz
  # Python message modules for genpy's bindings of our msg/ (std/geometry/sensor/nav/viz/tf2)
  python3-std-msgs python3-geometry-msgs python3-sensor-msgs python3-nav-msgs
  python3-visualization-msgs python3-tf2-msgs
  # experiments: PNG plots from CSV (scripts/plot_segway.py, run with /usr/bin/python3)
  python3-matplotlib
  # README screenshot of rviz on a virtual display (scripts/rviz_screenshot.sh): Xvfb, its
  # xauth cookie, the window query (xwininfo) and the screen grab (scrot)
  xvfb xauth x11-utils scrot
)

missing=()
for pkg in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$pkg")
  fi
done
if ((${#missing[@]})); then
  SUDO=""
  if [[ $(id -u) -ne 0 ]]; then SUDO="sudo"; fi
  log "installing ${#missing[@]} Debian packages: ${missing[*]}"
  $SUDO env DEBIAN_FRONTEND=noninteractive apt-get update -q
  $SUDO env DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends "${missing[@]}"
else
  log "Debian packages: all ${#PACKAGES[@]} present"
fi

# ---------------------------------------------------------------- ANYmal C description
# From the PyPI wheel of example-robot-data (BSD-3-Clause): download only (no install), unzip
# only the ANYmal C folder into the cache.
marker="$ROBOT_DATA_DIR/.complete"
if [[ -f "$marker" ]]; then
  log "ANYmal C description: present in $ROBOT_DATA_DIR"
else
  log "fetching example-robot-data==$ROBOT_DATA_VERSION from PyPI into $ROBOT_DATA_DIR"
  tmp=$(mktemp -d)
  trap 'rm -rf "$tmp"' EXIT
  # pip only downloads here; /usr/bin/python3 has pip from python3-pip.
  /usr/bin/python3 -m pip download --quiet --no-deps --only-binary=:all: \
    --dest "$tmp" "example-robot-data==$ROBOT_DATA_VERSION"
  wheel=$(ls "$tmp"/example_robot_data-*.whl)
  prefix="cmeel.prefix/share/example-robot-data"
  unzip -q "$wheel" "$prefix/$DESCRIPTION/*" -d "$tmp/unpacked"
  rm -rf "$ROBOT_DATA_DIR"
  mkdir -p "$ROBOT_DATA_DIR/robots"
  mv "$tmp/unpacked/$prefix/$DESCRIPTION" "$ROBOT_DATA_DIR/robots/"
  # The URDF names its meshes package://example-robot-data/...: make the folder a ROS package of
  # that name (found through ROS_PACKAGE_PATH) and also write a copy with file:// URIs.
  cat > "$ROBOT_DATA_DIR/package.xml" <<XML
<?xml version="1.0"?>
<package format="2">
  <name>example-robot-data</name>
  <version>$ROBOT_DATA_VERSION</version>
  <description>ANYmal C description from the PyPI wheel example-robot-data $ROBOT_DATA_VERSION</description>
  <maintainer email="none@example.invalid">fetched by perceptive_mpc/scripts/setup.sh</maintainer>
  <license>BSD-3-Clause</license>
</package>
XML
  urdf="$ROBOT_DATA_DIR/$DESCRIPTION/urdf/anymal.urdf"
  sed "s#package://example-robot-data/#file://$ROBOT_DATA_DIR/#g" "$urdf" \
    > "$ROBOT_DATA_DIR/$DESCRIPTION/urdf/anymal_file_uris.urdf"
  sha256sum "$urdf" > "$marker"
  log "ANYmal C description ready: $urdf"
fi
