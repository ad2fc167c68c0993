#!/usr/bin/env bash
# Whole-process timings of the commands a user waits for (what the README's table of
# measured figures reports): hyperfine, the mean (and range) of at least 7 runs after a warm-up.
# Needs `hyperfine` (apt-get install hyperfine, or cargo install hyperfine --version 1.20.0 --locked) and a release
# build (cargo build --release).
set -euo pipefail
cd "$(dirname "$0")/.."
bin=target/release/valve-designer
command -v hyperfine >/dev/null || { echo "install hyperfine: cargo install hyperfine --version 1.20.0 --locked" >&2; exit 1; }
[ -x "$bin" ] || { echo "build first: cargo build --release" >&2; exit 1; }
hyperfine -N --warmup 3 --runs 15 --export-markdown /dev/stdout \
  "$bin bode --model dynamic" \
  "$bin bode" \
  "$bin report" \
  "$bin curves" \
  "$bin reachable --boundary --freqs-hz 0.1,0.2154,0.4642,1,2.154,4.642,10,21.54,46.42,100"
hyperfine -N --warmup 1 --runs 7 --export-markdown /dev/stdout \
  "$bin stability"
hyperfine -N --warmup 1 --runs 7 --export-markdown /dev/stdout \
  "$bin montecarlo --samples 10000"
