#!/usr/bin/env bash
# Installs the Python packages of the MCAP tests (tools/tests/mcap_*.rs) for `python3` on
# PATH: mcap and mcap-ros2-support (an independent reader of what `wivi export mcap` writes)
# and rosbags (writes a ROS 2 bag the way a robot's recorder does, for `wivi import mcap`).
# Installs nothing that is already there.
set -euo pipefail
# Pinned to the versions the tests were written against (rosbags' API changes between minor
# releases).
pins=(mcap==1.6.0 mcap-ros2-support==0.6.0 rosbags==0.11.9)
python3 -c "import mcap, mcap_ros2, rosbags" 2>/dev/null && exit 0
echo "wivi setup: installing the Python packages mcap, mcap-ros2-support, rosbags" >&2
python3 -m pip install --quiet --disable-pip-version-check "${pins[@]}"
