#!/usr/bin/env bash
# scripts/bench-tables on a hand-made glint_bench JSON (fixture.json): every table line it
# must print, with the ratios computed from the medians (a paired case without a round trip
# is a run from before that counter), and a paired case's repetitions by spell (three, two
# of them with a round trip over 200 ns). Two rows of the fixture must not reach the
# tables: a mean that is not the median, after it (a reader keeping the last row would take
# it), and an in-turn case, glint-vs-embree-refit/, whose name contains embree-refit/'s,
# before that one (a reader matching anywhere in the name would take it).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
out="$("$here/../../scripts/bench-tables" "$here/fixture.json")"
expected=(
    "Machine: Test CPU, 2 CPUs at 2445 MHz, Glint's ISA avx2 (supported: scalar sse4 avx2);\
 run of 2026-12-22T00:00:00+00:00"
    "| dragon-room:1 | 871,426 | 80.0 ms | 40.0 ms | 2.00x | 200.0 ms | 5.00x | 44.0 ms | 16.0 ms |"
    "| dragon-room:1 | 1.00 / 2.00 |"
    "| avx2 | 600 M | 6.00x | 1.60 G | 8.00x | 14.0 ms | 5.00x |"
    "| scalar | 100 M | 1.00x | 200 M | 1.00x | 70.0 ms | 1.00x |"
    "Flattening the full dragon (flatten/) at 1 / 2 threads: 8.00 ms / 5.00 ms"
    "| dragon-room:1/reflect/threads:2 | 80.0 ms | 42.0 ms | 1.90x | 310 ns |"
    "| machine-speedup/leaf/threads:2 | 54.0 ms | 27.0 ms | 2.00x | - |"
    "| embree-refit/dragon-room:1/reflect/threads:2 | 44.0 ms | 40.0 ms | 1.10x |"
    "A cache line from one CPU to the other and back (machine-transfer/): 125 ns"
    "| dragon-room:1/diffuse/threads:2 | 1.840x (3) | 1.820x (2) | 1.950x (1) |"
)
status=0
for line in "${expected[@]}"; do
    if ! grep -qxF -- "$line" <<<"$out"; then
        echo "bench-tables: missing line: $line" >&2
        status=1
    fi
done
if [[ $status -ne 0 ]]; then
    echo "--- bench-tables printed:" >&2
    echo "$out" >&2
fi
exit $status
