# Shared by the bash CLI tests: fail MESSAGE, and
#   refused WHAT EXPECTED... -- COMMAND...: the command exits 2 with every EXPECTED text in its
#   error output (written to out.txt / err.txt in the current directory).
fail() { echo "FAIL: $*" >&2; exit 1; }
refused() {
  local what="$1"; shift; local want=()
  while [ "$1" != -- ]; do want+=("$1"); shift; done; shift
  local rc=0; "$@" > out.txt 2> err.txt || rc=$?
  [ "$rc" -eq 2 ] || fail "$what: exit $rc, not 2: $(cat err.txt)"
  for t in "${want[@]}"; do grep -qF -- "$t" err.txt || fail "$what: '$t' not in: $(cat err.txt)"; done
}
