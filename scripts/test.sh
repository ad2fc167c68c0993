#!/usr/bin/env bash
# The test command of the README, and what CI runs (`.ci/run` calls this).
# Installs what the tests need when it is missing (as root through apt-get; otherwise it
# says what to install), then: format check, clippy with -D warnings, every test.
set -euo pipefail
cd "$(dirname "$0")/.."

# System packages the tests need: Mesa's CPU Vulkan driver (lavapipe) for the wgpu
# off-screen rendering of the UI snapshot tests; EGL/GL Mesa as wgpu's fallback adapter.
packages=(mesa-vulkan-drivers libegl1 libegl-mesa0 libgl1-mesa-dri)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null; then
    echo "test.sh: installing ${missing[*]}"
    DEBIAN_FRONTEND=noninteractive apt-get update -qq
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${missing[@]}"
  else
    echo "test.sh: missing system packages: ${missing[*]}" >&2
    echo "test.sh: install them with: sudo apt-get install -y ${missing[*]}" >&2
    exit 1
  fi
fi

# Headless Chromium (Debian's chromium, /usr/bin/chromium) for the review's browser test
# and GNU parallel for the README's sharded Monte Carlo recipe: installed as root when
# missing; otherwise those tests skip here (listed after the run) and fail on CI.
tools=()
[ -x /usr/bin/chromium ] || tools+=(chromium)
command -v parallel >/dev/null || tools+=(parallel)
if [ ${#tools[@]} -gt 0 ]; then
  if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null; then
    echo "test.sh: installing ${tools[*]}"
    DEBIAN_FRONTEND=noninteractive apt-get update -qq
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${tools[@]}" >/dev/null
  else
    echo "test.sh: missing ${tools[*]}: the browser test and the parallel recipe will be skipped" >&2
    echo "test.sh: install them with: sudo apt-get install -y ${tools[*]}" >&2
  fi
fi

echo "== cargo fmt --check"
cargo fmt --all -- --check
echo "== cargo clippy --all-targets -- -D warnings"
cargo clippy --release --all-targets --locked -- -D warnings
echo "== cargo check --no-default-features (the library without the screenshot harness)"
cargo check --release --lib --locked --no-default-features
echo "== cargo test"
# A test that cannot run a check here (e.g. no Rerun CLI) passes but says so in this log;
# it is listed after the run, passed or not, so that a skipped check is seen.
skipped="$(mktemp)"
export VALVE_DESIGNER_SKIPPED_LOG="$skipped"
report_skipped() {
  if [ -s "$skipped" ]; then
    echo "== checks SKIPPED on this machine:"
    sort -u "$skipped" | sed 's/^/   /'
  else
    echo "== no check skipped"
  fi
  rm -f "$skipped"
}
trap report_skipped EXIT
cargo test --release --locked
echo "== all checks passed"
