#!/usr/bin/env bash
# Fails if any of the project's C++ sources is not clang-formatted
# (.clang-format; Debian 12's clang-format 14).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
cd "$root"
git ls-files -z '*.cc' '*.h' | xargs -0 clang-format --dry-run -Werror
echo "rcmik: every C++ source is clang-formatted"
