#!/usr/bin/env bash
# clang-tidy (.clang-tidy) and cppcheck over src/ include/ tools/ python/, exactly as CI runs them;
# any finding fails. Usage: scripts/static_checks.sh [build-dir] (default build-tidy/: a gcc
# configure with a compile database; nothing is compiled). TIDY=0 or CPPCHECK=0 skips one.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build-tidy}
jobs=$(nproc)

"$root/scripts/install_deps.sh"
missing=()
for p in clang-tidy cppcheck; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  echo "installing: ${missing[*]}"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

status=0
if [ "${TIDY:-1}" != 0 ]; then
  mkdir -p "$build"
  cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DCMAKE_EXPORT_COMPILE_COMMANDS=ON \
    -DPCL_GREENSEG_BUILD_BENCHMARKS=OFF > "$build/configure.log" 2>&1 ||
    { cat "$build/configure.log"; exit 1; }
  # Library and tool sources (the headers of include/ through them, HeaderFilterRegex);
  # test/ is not checked. Every warning is an error (WarningsAsErrors in .clang-tidy).
  start=$(date +%s)
  log="$build/clang-tidy.log"
  if run-clang-tidy -quiet -j "$jobs" -p "$build" "^$root/(src|tools|python)/" > "$log" 2>&1; then
    echo "clang-tidy: no findings ($(( $(date +%s) - start )) s)"
  else
    # run-clang-tidy passes --use-color itself: strip the escapes.
    sed 's/\x1b\[[0-9;]*m//g' "$log" | grep -E '(warning|error): ' | sort -u || cat "$log"
    echo "clang-tidy: findings above (full log: $log)"
    status=1
  fi
fi
if [ "${CPPCHECK:-1}" != 0 ]; then
  start=$(date +%s)
  # -I only (no compile database): PCL's headers would make cppcheck take many minutes and
  # report inside them; missingIncludeSystem is the resulting note about <pcl/...>.
  if cppcheck --enable=warning,performance,portability --inline-suppr --error-exitcode=1 \
      --std=c++17 --language=c++ -I "$root/include" -I "$root/src" -I "$root/tools" -I "$root/python" \
      -j "$jobs" --quiet --suppress=missingIncludeSystem \
      "$root/src" "$root/include" "$root/tools" "$root/python"; then
    echo "cppcheck: no findings ($(( $(date +%s) - start )) s)"
  else
    echo "cppcheck: findings above"
    status=1
  fi
fi
exit $status
