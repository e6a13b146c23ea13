#!/usr/bin/env bash
# gait_dyn against Pinocchio (C++, built here from PyPI's `pin` and `cmeel-eigen` headers,
# -O3 -march=native) on the same URDFs (read by gait_dyn, handed to the harness joint by joint
# and checked by RNEA), interleaved in one invocation so that the ratio is never taken across
# runs: each round runs ours then theirs for every (model, algorithm); the table gives the
# medians over the rounds and the ratio ours / Pinocchio's faster convention.
#
# Usage: bash benches/pinocchio_compare.sh [--native] [--rounds N]
#   --native   also build and time gait_dyn with RUSTFLAGS="-C target-cpu=native"
#              (own target dir target/native; rebuilds every dependency once)
# Environment: PINBENCH_VENV (default target/pinbench-venv), the venv that holds pin and
# cmeel-eigen (made and filled from PyPI when absent).
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
cd "$ROOT"
ROUNDS=5
NATIVE=0
while [ $# -gt 0 ]; do
  case "$1" in
    --native) NATIVE=1 ;;
    --rounds) ROUNDS=$2; shift ;;
    *) echo "unknown argument $1" >&2; exit 2 ;;
  esac
  shift
done
VENV=${PINBENCH_VENV:-$ROOT/target/pinbench-venv}
if ! "$VENV/bin/python" -c "import cmeel, pinocchio" 2>/dev/null; then
  python3 -m venv "$VENV"
  "$VENV/bin/pip" install -q "pin==4.1.0" cmeel-eigen
fi
PREFIX=$(echo "$VENV"/lib/python3*/site-packages/cmeel.prefix)
OUT=$ROOT/target/pinbench
mkdir -p "$OUT"
if [ ! -x "$OUT/harness" ] || [ benches/pinocchio/harness.cpp -nt "$OUT/harness" ]; then
  echo "# building the Pinocchio harness (g++ -O3 -march=native, header-only)" >&2
  # Pinocchio's own interface definitions (lib/cmake/pinocchio), without
  # PINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION: the algorithms compile here from the headers, and
  # no prebuilt Pinocchio library is linked (the harness builds its models itself).
  g++ -std=c++17 -O3 -march=native -DNDEBUG -DBOOST_MPL_LIMIT_LIST_SIZE=30 \
    -DBOOST_MPL_LIMIT_VECTOR_SIZE=30 -DBOOST_MPL_CFG_NO_PREPROCESSED_HEADERS \
    -DBOOST_FUSION_INVOKE_MAX_ARITY=12 -I"$PREFIX/include" -I"$PREFIX/include/eigen3" \
    benches/pinocchio/harness.cpp -o "$OUT/harness"
fi
bench_exe() { # the bench binary cargo builds (last "Executable" line)
  "$@" cargo bench --bench dynamics --no-run 2>&1 | tee /dev/stderr |
    sed -n 's/.*Executable benches\/dynamics.rs (\(.*\))/\1/p' | tail -1
}
echo "# building gait_dyn's bench binary" >&2
OURS=$(bench_exe env)
NATIVE_EXE=""
if [ "$NATIVE" = 1 ]; then
  NATIVE_EXE=$(bench_exe env CARGO_TARGET_DIR=target/native RUSTFLAGS="-C target-cpu=native")
fi
# model, URDF for RNEA/CRBA, URDF for ABA, calls per run (~0.2 s each)
MODELS="gait_skeleton:urdf/gait_skeleton.urdf:urdf/gait_skeleton_pelvis_inertia.urdf:300000
chain_6:urdf/bench/chain_6.urdf:urdf/bench/chain_6.urdf:300000
chain_96:urdf/bench/chain_96.urdf:urdf/bench/chain_96.urdf:15000"
# The models for the harness, as gait_dyn reads the URDFs (checked by the harness's RNEA).
for line in $MODELS; do
  IFS=: read -r name urdf aba_urdf calls <<<"$line"
  GAIT_DYN_DUMP=$urdf "$OURS" >"$OUT/$name.txt"
  GAIT_DYN_DUMP=$aba_urdf "$OURS" >"$OUT/${name}_aba.txt"
done
RAW=$OUT/raw.txt
: > "$RAW"
echo "# $(date -u '+%Y-%m-%d %H:%M UTC'), $(nproc) cores, load average $(cut -d' ' -f1-3 /proc/loadavg) (start)"
for r in $(seq "$ROUNDS"); do
  for line in $MODELS; do
    IFS=: read -r name urdf aba_urdf calls <<<"$line"
    for alg in rnea aba crba; do
      u=$OUT/$name.txt; [ "$alg" = aba ] && u=$OUT/${name}_aba.txt
      echo "$name $alg ours $(GAIT_DYN_TIME=$alg/$name/$calls "$OURS")" >>"$RAW"
      if [ -n "$NATIVE_EXE" ]; then
        echo "$name $alg native $(GAIT_DYN_TIME=$alg/$name/$calls "$NATIVE_EXE")" >>"$RAW"
      fi
      echo "$name $alg pin_local $("$OUT/harness" "$u" $alg $calls local)" >>"$RAW"
      if [ "$alg" != rnea ]; then
        echo "$name $alg pin_world $("$OUT/harness" "$u" $alg $calls world)" >>"$RAW"
      fi
    done
  done
done
echo "# load average $(cut -d' ' -f1-3 /proc/loadavg) (end); $ROUNDS rounds, medians in ns per call"
python3 - "$RAW" <<'PY'
import statistics, sys
from collections import defaultdict
t = defaultdict(list)
for line in open(sys.argv[1]):
    m, a, who, ns = line.split()
    t[(m, a, who)].append(float(ns))
med = {k: statistics.median(v) for k, v in t.items()}
native = any(k[2] == "native" for k in med)
head = "| benchmark | gait_dyn | " + ("gait_dyn native | " if native else "") + \
       "Pinocchio LOCAL | Pinocchio WORLD | ratio (ours / faster Pinocchio) |" + \
       (" ratio native |" if native else "")
print(head)
print("|" + "---|" * (head.count("|") - 1))
for m in ["gait_skeleton", "chain_6", "chain_96"]:
    for a in ["rnea", "aba", "crba"]:
        ours = med[(m, a, "ours")]
        pl = med[(m, a, "pin_local")]
        pw = med.get((m, a, "pin_world"))
        best = min(pl, pw) if pw else pl
        row = f"| {a}/{m} | {ours:.0f} | "
        if native:
            row += f"{med[(m, a, 'native')]:.0f} | "
        row += f"{pl:.0f} | {pw:.0f} | " if pw else f"{pl:.0f} | – | "
        row += f"{ours / best:.2f}× |"
        if native:
            row += f" {med[(m, a, 'native')] / best:.2f}× |"
        print(row)
PY
