#!/usr/bin/env bash
# Installs the Python packages of the MCAP tests (tools/tests/mcap_*.rs) for `python3` on
# PATH: mcap and mcap-ros2-support (an independent reader of what `wivi export mcap` writes)
# and rosbags (writes a ROS 2 bag the way a robot's recorder does, for `wivi import mcap`).
# Installs nothing that is already there.
set -euo pipefail
python3 -c "import mcap, mcap_ros2, rosbags" 2>/dev/null && exit 0
echo "wivi setup: installing the Python packages mcap, mcap-ros2-support, rosbags" >&2
python3 -m pip install --quiet --disable-pip-version-check mcap mcap-ros2-support rosbags
