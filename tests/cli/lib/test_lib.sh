# Sourced by the CLI tests (tests/cli/*.sh): a scratch folder `$work`, removed on exit,
# and `fail MESSAGE`, which reports a failed check and counts it in `$failures`.
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failures=0
fail() {
    echo "FAIL: $*" >&2
    failures=$((failures + 1))
}
