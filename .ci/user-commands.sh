#!/usr/bin/env bash
# The README's commands as a new user meets them: a scratch copy of the repository's tracked
# files, a fresh venv with the main install only (`pip install -e .`, no test extras, so nothing
# that the tests pull in can hide a missing dependency), the first command on the tiny grid, then
# every follow-up command the README gives, with small arguments. Each command runs even if an
# earlier one failed; the script fails if any did and names them.
# Usage: bash .ci/user-commands.sh [SCRATCH_DIR]   (default: a temporary directory, removed after)
set -uo pipefail
repo="$(cd "$(dirname "$0")/.." && pwd)"
if [[ $# -ge 1 ]]; then
    scratch="$1"; mkdir -p "$scratch"
else
    scratch="$(mktemp -d)"; trap 'rm -rf "$scratch"' EXIT
fi
git -C "$repo" ls-files -z | tar -C "$repo" --null -T - -c | tar -C "$scratch" -x
cd "$scratch"

failed=()
run() {  # run one command as the user types it; record a failure instead of stopping
    echo "::: $(date +%T) $*"
    if ! "$@"; then
        echo "::: FAILED: $*"
        failed+=("$*")
    fi
}
expect_exit() {  # run a command that must fail with the given exit status (a refused input)
    local want="$1"; shift
    echo "::: $(date +%T) (expect exit $want) $*"
    "$@"
    local got=$?
    if [[ $got -ne $want ]]; then
        echo "::: FAILED (exit $got, expected $want): $*"
        failed+=("$* (exit $got, expected $want)")
    fi
}

python3.11 -m venv .venv && . .venv/bin/activate && pip install -q -e . || exit 1

# "Two commands": the first one, on the tiny grid; then the report command that follows it
run snakemake --cores 2 --configfile config/test.yaml
run snakemake --report reports/workflow-report.html
for f in paper dataset benchmark faults workflow-report; do run test -s "reports/$f.html"; done

# "The workflow": a target of the finished run, and the style check
run snakemake --cores 2 --configfile config/test.yaml data/dataset/datapackage.json
run snakemake --lint

# "The command line", with small arguments
run gearlib --help
for cmd in stiffness simulate features modes bench; do run gearlib "$cmd" --help; done
run gearlib --version
run gearlib stiffness --crack-depth 1.1 --out k.parquet
run gearlib simulate --crack-depth 1.1 --torque 40 --speed 1000 --duration 0.1 --out s.parquet --quiet
run gearlib features s.parquet --channel acc_y2 --json
run gearlib modes --json
run gearlib bench --json
# a bad value exits with status 2 and writes nothing
expect_exit 2 gearlib simulate --crack-depth 3 --torque 40 --speed 1000 --duration 0.05 --out bad.parquet
run test ! -e bad.parquet

if [[ ${#failed[@]} -gt 0 ]]; then
    printf '::: %d README command(s) failed:\n' "${#failed[@]}"
    printf '  %s\n' "${failed[@]}"
    exit 1
fi
echo "::: $(date +%T) every README command worked"
