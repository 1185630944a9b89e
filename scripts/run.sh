#!/usr/bin/env bash
# Builds and starts the game (the launch menu), on a fresh Debian-like
# machine or a developer's. Arguments go to `roview`, e.g.
# `./scripts/run.sh --scenario assets/scenarios/hull-survey.toml`.
#
# As root it first installs the system packages the build and the game
# need; as a normal user it only checks for them and says what is missing.
set -euo pipefail
cd "$(dirname "$0")/.."

# - pkg-config, libudev-dev: gilrs (gamepads) builds against libudev.
# - libasound2-dev: rodio's ALSA output (sound; silent without a device).
# - mesa-vulkan-drivers, libvulkan1: lavapipe, software Vulkan for
#   machines without a GPU driver.
# - winit's X11/Wayland libraries.
packages=(pkg-config libudev-dev libasound2-dev mesa-vulkan-drivers libvulkan1
  libx11-6 libx11-xcb1 libxcursor1 libxrandr2 libxi6 libxkbcommon0
  libxkbcommon-x11-0 libwayland-client0)

# shellcheck source=scripts/ensure-packages.sh
. scripts/ensure-packages.sh
ensure_packages "${packages[@]}"

exec cargo run --release --locked -- "$@"
