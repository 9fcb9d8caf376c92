#!/usr/bin/env bash
# Mutation run (mutmut) over the numerical core, the check and the provisions, with the
# fast test subset named in pyproject.toml [tool.mutmut]. Not part of CI or of the normal
# test run: it takes hours over everything, minutes per module.
#
#   benchmarks/mutation.sh                              # every mutant of the configured files
#   benchmarks/mutation.sh 'vbicheck.compare*'          # only the mutants whose name matches
#   benchmarks/mutation.sh 'vbicheck.core.amplification*' 'vbicheck.core.bridge*'
#
# It works in a scratch copy of the checkout (MUTATION_DIR, default a new temporary
# folder, kept for `mutmut show NAME` afterwards), on one core and one BLAS thread
# (MUTATION_CHILDREN, default 1), and prints mutmut's per-mutant results and a summary.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
python=${PYTHON:-python}
work=${MUTATION_DIR:-$(mktemp -d -t vbicheck-mutation.XXXXXX)}
children=${MUTATION_CHILDREN:-1}
export OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 MKL_NUM_THREADS=1 PYTHONHASHSEED=0

"$python" -c "import mutmut" 2>/dev/null || {
  echo "error: mutmut is not installed; pip install 'mutmut>=3.3,<4'" >&2; exit 2; }
mkdir -p "$work"
# the tracked files only (no caches, no reports)
(cd "$root" && git ls-files -z | tar --null -T - -cf -) | tar -xf - -C "$work"
cd "$work"
echo "mutation run in $work ($children child process(es))"
set +e
"$python" -m mutmut run --max-children "$children" "$@"
status=$?
set -e
"$python" -m mutmut results --all true > results.txt 2>&1 || "$python" -m mutmut results > results.txt 2>&1
cat results.txt
"$python" - <<'PY'
import collections, re
counts = collections.Counter()
for line in open("results.txt", encoding="utf-8"):
    m = re.match(r"\s*(\S+): (.+)$", line)
    if m:
        counts[m.group(2).strip()] += 1
total = sum(counts.values())
print("summary: " + ", ".join(f"{k} {v}" for k, v in sorted(counts.items())) + f"; total {total}")
PY
exit $status
