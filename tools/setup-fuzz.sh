#!/usr/bin/env bash
# Installs what the fuzz job needs beyond tools/setup.sh: clang and its
# runtime libraries (libclang_rt.fuzzer, ASan, UBSan). Safe to re-run.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/setup.sh
packages=(clang libclang-rt-14-dev)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && { echo "setup-fuzz: clang and libFuzzer present"; exit 0; }
echo "setup-fuzz: installing ${missing[*]}"
sudo_cmd=()
[ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
"${sudo_cmd[@]}" apt-get update -qq
DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
