#!/usr/bin/env bash
# Scenes and output folders as an attacker would leave them (docs/SECURITY.md), run by `crowdik
# run` on the CPU reference: each case states what must hold, then checks it.
# Usage: hostile_outputs.sh path/to/crowdik scratch-dir
set -u
crowdik=$1
dir=$2
rm -rf "$dir"
mkdir -p "$dir"
failed=0
fail() { echo "FAILED: $*"; failed=1; }

# scene NAME OUTPUTS-JSON [NAME-FIELD]: a 4-walker, 3-frame scene on a plane, CPU backend.
scene() {
  printf '{"name": %s, "terrain": {"type": "plane"}, "crowd": {"count": 4}, "frames": 3, "backend": "cpu", "outputs": %s}\n' \
    "${3:-\"hostile\"}" "$2" >"$dir/$1.json"
}
run() { "$crowdik" run "$dir/$1.json" --out-dir "$dir/$1.out" >"$dir/$1.stdout" 2>"$dir/$1.stderr"; }

# A link planted under the part's name is removed, not written through; the victim is unchanged.
echo "victim" >"$dir/victim"
mkdir -p "$dir/part_link.out"
ln -s "$dir/victim" "$dir/part_link.out/stats.json.part"
scene part_link '{"stats": "stats.json"}'
run part_link || fail "part_link: the run failed: $(cat "$dir/part_link.stderr")"
[ "$(cat "$dir/victim")" = "victim" ] || fail "part_link: the victim was written through the link"
[ -f "$dir/part_link.out/stats.json" ] && [ ! -L "$dir/part_link.out/stats.json" ] ||
  fail "part_link: stats.json is not a regular file"
[ ! -e "$dir/part_link.out/stats.json.part" ] || fail "part_link: the part is left behind"

# A link under the output's own name is replaced, not followed.
echo "victim" >"$dir/victim2"
mkdir -p "$dir/name_link.out"
ln -s "$dir/victim2" "$dir/name_link.out/stats.json"
scene name_link '{"stats": "stats.json"}'
run name_link || fail "name_link: the run failed: $(cat "$dir/name_link.stderr")"
[ "$(cat "$dir/victim2")" = "victim" ] || fail "name_link: the victim was written through the link"

# A linked sub-folder of the output folder that points elsewhere is refused before the run.
mkdir -p "$dir/elsewhere" "$dir/sub_link.out"
ln -s "$dir/elsewhere" "$dir/sub_link.out/sub"
scene sub_link '{"stats": "sub/stats.json"}'
if run sub_link; then fail "sub_link: the run succeeded"; fi
grep -q "is outside the output folder" "$dir/sub_link.stderr" || fail "sub_link: $(cat "$dir/sub_link.stderr")"
[ -z "$(ls -A "$dir/elsewhere")" ] || fail "sub_link: something was written in the linked folder"
grep -q "frames on the" "$dir/sub_link.stderr" && fail "sub_link: refused only after the run"

# An output name with markup never reaches the page: refused by the scene reader.
scene markup '{"glb": "crowd.glb\" onload=\"alert(1)", "viewer": true}'
if run markup; then fail "markup: the run succeeded"; fi
grep -q "may hold only letters, digits" "$dir/markup.stderr" || fail "markup: $(cat "$dir/markup.stderr")"
[ ! -e "$dir/markup.out" ] || ! grep -rq "onload" "$dir/markup.out" || fail "markup: a page has the attribute"

# Outputs that would overwrite each other, the viewer's own files included, are refused.
scene over_js '{"glb": "viewer.js", "viewer": true}'
if run over_js; then fail "over_js: the run succeeded"; fi
grep -q "are both 'viewer.js'" "$dir/over_js.stderr" || fail "over_js: $(cat "$dir/over_js.stderr")"
scene over_html '{"glb": "crowd.glb", "viewer": true, "stats": "crowd.html"}'
if run over_html; then fail "over_html: the run succeeded"; fi
grep -q "are both 'crowd.html'" "$dir/over_html.stderr" || fail "over_html: $(cat "$dir/over_html.stderr")"
scene part_name '{"stats": "stats.json.part"}'
if run part_name; then fail "part_name: the run succeeded"; fi
grep -q "must not end in .part" "$dir/part_name.stderr" || fail "part_name: $(cat "$dir/part_name.stderr")"

# Escape sequences from a scene reach the terminal escaped: in the report and in an error.
scene terminal '{"stats": "stats.json"}' '"\u001b]0;pwned\u0007\u001b[2J"'
run terminal || fail "terminal: the run failed: $(cat "$dir/terminal.stderr")"
if grep -q $'\x1b' "$dir/terminal.stdout" "$dir/terminal.stderr"; then fail "terminal: a raw ESC was printed"; fi
grep -qF '\x1b]0;pwned\x07' "$dir/terminal.stdout" || fail "terminal: the name is not shown escaped: $(cat "$dir/terminal.stdout")"
printf '{"terrain": {"type": "png", "file": "\\u001b[2Jhills.png"}}\n' >"$dir/terminal_error.json"
if "$crowdik" run "$dir/terminal_error.json" --out-dir "$dir/te.out" >/dev/null 2>"$dir/te.stderr"; then
  fail "terminal_error: the run succeeded"
fi
if grep -q $'\x1b' "$dir/te.stderr"; then fail "terminal_error: a raw ESC was printed"; fi
grep -qF '\x1b[2J' "$dir/te.stderr" || fail "terminal_error: $(cat "$dir/te.stderr")"

# An output folder that cannot be made fails before the first frame, with the system's reason.
echo "a file" >"$dir/not_a_folder"
scene late '{"stats": "stats.json"}'
if "$crowdik" run "$dir/late.json" --out-dir "$dir/not_a_folder/out" >/dev/null 2>"$dir/late.stderr"; then
  fail "late: the run succeeded"
fi
grep -q "Not a directory" "$dir/late.stderr" || fail "late: no reason: $(cat "$dir/late.stderr")"
grep -q "frames on the" "$dir/late.stderr" && fail "late: refused only after the run"

# A full disk fails before the first frame too, with the system's reason and the size asked for:
# a 1 MiB tmpfs (root may mount one; elsewhere the case says it did not run) cannot take a .glb
# of 100 humanoids over 60 frames.
mkdir -p "$dir/full"
if mount -t tmpfs -o size=1m tmpfs "$dir/full" 2>/dev/null; then
  printf '{"terrain": {"type": "plane"}, "crowd": {"count": 100}, "frames": 60, "backend": "cpu", "outputs": {"glb": "crowd.glb"}}\n' >"$dir/full.json"
  if "$crowdik" run "$dir/full.json" --out-dir "$dir/full/out" >/dev/null 2>"$dir/full.stderr"; then
    fail "full: the run succeeded"
  fi
  grep -q "No space left on device" "$dir/full.stderr" || fail "full: no reason: $(cat "$dir/full.stderr")"
  grep -q "frames on the" "$dir/full.stderr" && fail "full: refused only after the run"
  [ -z "$(ls -A "$dir/full/out" 2>/dev/null)" ] || fail "full: files were left: $(ls -A "$dir/full/out")"
  umount "$dir/full"
else
  echo "full: not run (no tmpfs could be mounted here)"
fi

[ "$failed" -eq 0 ] && echo "hostile outputs: every case held"
exit "$failed"
