#!/usr/bin/env bash
# Installs the system packages wivi needs on Debian 12, as root (CI) or through sudo:
#   libvulkan1, mesa-vulkan-drivers: Vulkan on the CPU through Mesa's lavapipe, for the
#   headless camera when no GPU is present (a GPU's own driver is used when there is one);
#   libegl1, libegl-mesa0, libgl1-mesa-dri: OpenGL on EGL through llvmpipe, the camera's
#   fallback backend (a test checks it renders what Vulkan renders);
#   python3-numpy, python3-pil: for /usr/bin/python3 to run the dataset reader example of
#   dataset/DATASET.md (a test runs it);
#   slurm-wlm, munge: a one-node Slurm for the sharded sweep's test (deploy/slurm/README.md;
#   only the packages: the test starts its own daemons and stops them);
#   chromium: a headless browser for the test of report.html (tools/tests/report_html.rs).
# Installs nothing that is already there.
set -euo pipefail
need=()
for pkg in libvulkan1 mesa-vulkan-drivers libegl1 libegl-mesa0 libgl1-mesa-dri python3-numpy python3-pil slurm-wlm munge chromium; do
  dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed" || need+=("$pkg")
done
if [ ${#need[@]} -gt 0 ]; then
  echo "wivi setup: installing ${need[*]}" >&2
  sudo=""; [ "$(id -u)" -eq 0 ] || sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${need[@]}" >/dev/null
fi
