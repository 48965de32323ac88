#!/usr/bin/env bash
# Bad command lines: each must fail (non-zero exit, no signal) with a sentence naming the bad
# part. Usage: refusals.sh path/to/crowdik
set -u
crowdik=$1
failed=0
expect() {  # expect "what the message must contain" args...
  local want=$1
  shift
  local out rc
  out=$("$crowdik" "$@" 2>&1)
  rc=$?
  if [ "$rc" -eq 0 ] || [ "$rc" -ge 128 ] || [[ "$out" != *"$want"* ]]; then
    echo "FAILED: crowdik $* -> exit $rc: $out"
    failed=1
  else
    echo "ok: crowdik $* -> exit $rc: ${out%%$'\n'*}"
  fi
}
expect "unknown command 'foo'" foo
expect "--seed: must not be negative" chains --seed -1
expect "--device-index: must not be negative" crowd --device-index -5
expect "--count" chains --count 0
expect "no-such-device" chains --device no-such-device
exit $failed
