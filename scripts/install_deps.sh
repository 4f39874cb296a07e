#!/usr/bin/env bash
# Installs the Debian 12 packages bpmcal builds against, only those missing. Idempotent.
set -euo pipefail
packages=(
  build-essential cmake pkg-config
  libeigen3-dev        # dense linear algebra (doe/ least squares, engine vectors)
  libnlopt-cxx-dev     # derivative-free global/local optimisers (calibration)
  libceres-dev         # nonlinear least squares + covariance (calibration refinement)
  libhdf5-dev          # snapshots, data set bundles, cluster files
  libcli11-dev         # command line
  libtomlplusplus-dev  # scene / spec / data set description files
  nlohmann-json3-dev   # every JSON file the tool reads or writes
  catch2               # unit tests (v2, single header)
  libsqlite3-dev       # crash-safe campaign ledger
  libssl-dev           # SHA-256 checksums (data sets, material records)
  libopenmpi-dev openmpi-bin  # campaigns across machines (mpirun -n K bpmcal calibrate)
  chromium             # headless browser: the report test renders the HTML report
  fonts-dejavu-core    # a font for the rendered report
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "install_deps: installing ${missing[*]}"
  SUDO=""
  if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
