#!/usr/bin/env bash
# The main job: installs what is missing, builds, and reports on the paper's
# two chains. (Until the solvers land: a kinematics report of KC-1 and KC-2 at q0.)
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
bash "$root/tools/install_dependencies.sh"
bash "$root/tools/build.sh"
rcmik="${BUILD_DIR:-$root/build}/bin/rcmik"
q0="0,-0.17,0,1.31,0,1.57,0,0,0"
report() {  # chain, first tool link, q0
  echo "== $1 at q0 =="
  "$rcmik" kinematics --urdf "$root/data/urdf/$1.urdf" --base base_link --tip link_ee --q "$3" \
    --trocar 0.406,-0.024,0.415 --shaft-from interface_link --shaft-to "$2" |
    /usr/bin/python3 -c 'import json, sys
d = json.load(sys.stdin)
print("tip position (m):    ", " ".join("%.6f" % v for v in d["position"]))
print("tip rotation (rows): ", d["rotation"])
print("manipulability:      ", "%.6f" % d["manipulability"])
print("RCM error (mm):      ", "%.4f" % (1e3 * d["rcm"]["error"]))'
}
report kc1 pitch_link "$q0"
report kc2 pitch_link_1 "$q0,0,0"
