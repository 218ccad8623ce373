# Shared by the command's end-to-end tests (sourced): check() runs a command and counts it
# passed when it exits with the expected status and its output (stdout and stderr) holds the
# pattern: a fixed string, or an extended regular expression when CHECK_GREP=-E; expect()
# counts a command passed when it succeeds.
pass=0
fail=0
check() {  # check NAME EXPECTED_RC PATTERN -- command...
  local name="$1" want="$2" pattern="$3"
  shift 4
  local out rc
  out=$("$@" 2>&1)
  rc=$?
  if [ "$rc" -ne "$want" ]; then
    echo "FAIL $name: exit $rc, expected $want"; echo "$out" | tail -30; fail=$((fail + 1)); return
  fi
  if [ -n "$pattern" ] && ! grep -q "${CHECK_GREP:--F}" -- "$pattern" <<<"$out"; then
    echo "FAIL $name: output lacks: $pattern"; echo "$out" | tail -30; fail=$((fail + 1)); return
  fi
  echo "ok   $name"
  pass=$((pass + 1))
}
expect() {  # expect NAME COMMAND...
  local name="$1"
  shift
  if "$@"; then echo "ok   $name"; pass=$((pass + 1)); else echo "FAIL $name"; fail=$((fail + 1)); fi
}
