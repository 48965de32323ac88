#!/usr/bin/env bash
# A batch larger than the process may allocate: crowdik must end with one sentence and exit
# code 3, not abort. Usage: out_of_memory.sh path/to/crowdik [sanitized]
set -u
if [ "${2:-}" = sanitized ]; then
  echo "skipped: under AddressSanitizer a failed allocation ends the process (no std::bad_alloc)"
  exit 77
fi
ulimit -v 800000  # KiB: 800 MB of address space, less than 2M chains need
out=$("$1" chains --count 2000000 2>&1)
rc=$?
echo "$out"
echo "exit code $rc"
[ "$rc" -eq 3 ] && [[ "$out" == *"crowdik: out of memory"* ]]
