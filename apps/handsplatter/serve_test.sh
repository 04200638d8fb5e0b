#!/usr/bin/env bash
# `handsplatter serve` for real: the binary on a loopback port, Debian's Chromium through the
# pages (scripts/serve_e2e.js: sign in, patient, two visits' photos uploaded and measured, the
# trend), then the faults: `kill -9` during an upload, during a measurement and during database
# writes, each followed by a restart that must find every completed visit and every byte of every
# uploaded file (sha256, their names), finish the interrupted measurement and keep the database
# whole; a backup taken while it runs; the gzip bomb and the oversized upload refused over the
# socket; a sweep video's visit; a second server on the same data refused; HTTPS. Prints the
# fault counts as one JSON line.
#
#   serve_test.sh BIN [OUT]      OUT keeps the screenshots (default: a temporary folder)
set -u
bin=$(realpath "$1")
repo=$(cd "$(dirname "$0")/../.." && pwd)
work=$(mktemp -d /tmp/hs_serve_test.XXXXXX)
out=${2:-$work/shots}
data=$work/data
fail=0
server_pid=
say() { echo "serve_test: $*"; }
bad() { echo "FAIL: $*"; fail=1; }
cleanup() {
  [[ -n $server_pid ]] && kill -9 "$server_pid" 2>/dev/null
  pkill -9 -f "$work/data/visits" 2>/dev/null
  rm -rf "$work"
}
trap cleanup EXIT

start_server() {
  : >"$work/server.log"
  "$bin" serve --data "$data" --listen 127.0.0.1:0 --max-file-mb 2 --max-files 40 >>"$work/server.log" 2>&1 &
  server_pid=$!
  for _ in $(seq 100); do
    port=$(sed -n 's|.*listening on http://127.0.0.1:\([0-9]*\)/.*|\1|p' "$work/server.log")
    [[ -n $port ]] && break
    sleep 0.1
  done
  [[ -n $port ]] || { bad "the server did not start"; cat "$work/server.log"; exit 1; }
  base=http://127.0.0.1:$port
}
kill_server() { kill -9 "$server_pid"; wait "$server_pid" 2>/dev/null; server_pid=; }
login() {
  rm -f "$work/jar"
  curl -s -o /dev/null -c "$work/jar" -d "user=admin&password=fault+test+password" "$base/login"
  csrf=$(curl -s -b "$work/jar" "$base/" | sed -n 's/.*name="csrf" value="\([0-9a-f]*\)".*/\1/p' | head -1)
  [[ ${#csrf} == 64 ]] || bad "no CSRF token after signing in"
}
upload_args() { for f in "$1"/*.png; do printf -- '-F\nphotos=@%s\n' "$f"; done; }
post_visit() {  # photos-dir date [curl options...] -> the visit id
  local dir=$1 date=$2; shift 2
  local -a files; mapfile -t files < <(upload_args "$dir")
  curl -s -o /dev/null -w '%{redirect_url}' -b "$work/jar" "$@" -F csrf="$csrf" -F date="$date" -F side=left \
    -F pose=rest "${files[@]}" "$base/patients/1/visits" | sed 's|.*/visits/||'
}
status_of() { curl -s -b "$work/jar" "$base/visits/$1/status" | sed -n 's/.*"status":"\([a-z]*\)".*/\1/p'; }
wait_done() {  # visit seconds
  for _ in $(seq $(($2 * 2))); do
    local s; s=$(status_of "$1")
    [[ $s == done || $s == failed ]] && { echo "$s"; return; }
    sleep 0.5
  done
  echo timeout
}
db() { sqlite3 "$data/handsplatter.db" "$@"; }
# Every stored file's bytes against its name (its sha256); every file a visit lists present.
# Prints "FILES DAMAGED".
check_files() {
  local n=0 d=0
  for f in "$data"/uploads/*; do
    [[ -f $f ]] || continue
    [[ $(sha256sum "$f" | cut -c1-64) == "$(basename "${f%.*}")" ]] || d=$((d + 1))
    n=$((n + 1))
  done
  while read -r name; do [[ -f $data/uploads/$name ]] || d=$((d + 1)); done < <(db "SELECT stored_name FROM uploads")
  echo "$n $d"
}

"$bin" -q synth --out "$work/cap1" --views 16 --size 480x360 --seed 5 >/dev/null || bad "synth 1"
"$bin" -q synth --out "$work/cap2" --views 16 --size 480x360 --seed 5 --capture-seed 6 --pose hook >/dev/null || bad "synth 2"

"$bin" serve --data "$data" --listen 127.0.0.1:0 >"$work/nouser.log" 2>&1
[[ $? == 2 ]] && grep -q "no user can sign in yet" "$work/nouser.log" || bad "serve without an account: $(cat "$work/nouser.log")"
echo "fault test password" | "$bin" serve --data "$data" --add-user admin || bad "--add-user"
"$bin" serve --data "$data" --add-user admin </dev/null 2>/dev/null && bad "an empty password was taken"
[[ $(db "SELECT COUNT(*) FROM users") == 1 ]] || bad "one user expected"
start_server

# 1. The browser's end to end.
if node "$repo/scripts/serve_e2e.js" "$base" "$out" admin "fault test password" "$work/cap1/images" "$work/cap2/images" >"$work/e2e.json"; then
  say "browser: $(cat "$work/e2e.json" | head -c 300)..."
else
  bad "the browser's end to end"; cat "$work/e2e.json"
fi
login
completed=$(db "SELECT COUNT(*) FROM visits WHERE status = 'done'")
[[ $completed == 2 ]] || bad "2 measured visits expected after the browser's, found $completed"
angles_of_first_two() {
  db "SELECT group_concat(a, ';') FROM (SELECT visit_id || finger || joint || ifnull(angle_deg, '') AS a FROM angles
      WHERE visit_id <= 2 ORDER BY visit_id, finger, joint)"
}
angles_before=$(angles_of_first_two)
files_before=$(check_files)
[[ $files_before == *" 0" ]] || bad "damaged or missing uploads after the browser's: $files_before"

# Over the socket: a gzip bomb (1 GiB of zeros in 1 MB) and a photo over --max-file-mb.
head -c 1073741824 /dev/zero | gzip -1 >"$work/bomb.gz"
code=$(curl -s -o /dev/null -w '%{http_code}' -b "$work/jar" -H "Content-Encoding: gzip" \
  -H "Content-Type: application/x-www-form-urlencoded" --data-binary @"$work/bomb.gz" "$base/patients")
[[ $code == 413 ]] || bad "the gzip bomb got $code, not 413"
head -c $((3 << 20)) /dev/urandom >"$work/big.png"
printf '\x89PNG\r\n\x1a\n' | dd of="$work/big.png" conv=notrunc status=none
code=$(curl -s -o "$work/big.out" -w '%{http_code}' -b "$work/jar" -F csrf="$csrf" -F date=2026-12-01 -F side=left -F pose=rest \
  -F "photos=@$work/big.png" "$base/patients/1/visits")
[[ $code == 400 ]] && grep -q "MB" "$work/big.out" || bad "an oversized photo got $code: $(head -c 200 "$work/big.out")"
kill -0 "$server_pid" || bad "the server died of the refusals"

faults=0
# 2. kill -9 in the middle of an upload (sent at 200 kB/s: about 20 s for the 16 photos).
for round in 1 2; do
  post_visit "$work/cap1/images" 2026-12-1$round --limit-rate 200K >/dev/null &
  sleep 3
  kill_server; faults=$((faults + 1))
  wait 2>/dev/null
  start_server; login
  [[ $(db "SELECT COUNT(*) FROM visits") == 2 ]] || bad "upload fault $round: a half-uploaded visit was recorded"
  [[ $(check_files) == "$files_before" ]] || bad "upload fault $round: the stored files changed"
done

# 3. kill -9 while a visit is being measured: the restart kills the orphan and measures it again.
visit=$(post_visit "$work/cap2/images" 2026-12-20)
for _ in $(seq 100); do grep -q "^poses:" "$data/visits/$visit/measure.log" 2>/dev/null && break; sleep 0.2; done
[[ $(status_of "$visit") == running ]] || bad "the third visit is not running"
kill_server; faults=$((faults + 1))
pgrep -f "$data/visits/$visit/photos" >/dev/null || say "(the measurement ended with the server)"
start_server; login
sleep 2
[[ $(pgrep -fc "measure $data/visits/$visit/photos") -le 1 ]] || bad "two measurements of one visit run at once"
"$bin" serve --data "$data" --backup "$work/backup" || bad "--backup while running"
[[ $(sqlite3 "$work/backup/handsplatter.db" "PRAGMA integrity_check") == ok ]] || bad "the backup's database is not whole"
[[ $(sqlite3 "$work/backup/handsplatter.db" "SELECT COUNT(*) FROM visits WHERE status = 'done'") == 2 ]] || bad "the backup lacks the measured visits"
result=$(wait_done "$visit" 240)
[[ $result == done ]] || { bad "the interrupted measurement ended $result"; tail -5 "$data/visits/$visit/measure.log"; }
grep -q "interrupted; it is queued again" "$work/server.log" || bad "the restart did not say it re-queued the visit"

# 4. kill -9 during database writes: patients added as fast as the server takes them.
for round in 1 2 3; do
  : >"$work/added"
  (for i in $(seq 400); do
     id="R$round-$i"
     [[ $(curl -s -o /dev/null -w '%{http_code}' -b "$work/jar" -d "csrf=$csrf&clinic_id=$id" "$base/patients") == 303 ]] && echo "$id" >>"$work/added"
   done) &
  writer=$!
  sleep 1.5
  kill_server; faults=$((faults + 1))
  kill "$writer" 2>/dev/null; wait "$writer" 2>/dev/null
  [[ $(db "PRAGMA integrity_check") == ok ]] || bad "database write fault $round: integrity_check failed"
  while read -r id; do
    [[ $(db "SELECT COUNT(*) FROM patients WHERE clinic_id = '$id'") == 1 ]] || bad "patient $id was acknowledged and lost"
  done <"$work/added"
  say "database fault $round: $(wc -l <"$work/added") acknowledged patients, all present"
  start_server; login
done

lost_visits=$((completed - $(db "SELECT COUNT(*) FROM visits WHERE status = 'done' AND id IN (SELECT id FROM visits ORDER BY id LIMIT 2)")))
[[ $(angles_of_first_two) == "$angles_before" ]] ||
  bad "the first two visits' angles changed"
files_after=$(check_files)
[[ $files_after == *" 0" ]] || bad "damaged or missing uploads at the end: $files_after"
# A sweep video instead of photos: stored as one .mp4 by its content, measured from its frames.
"$bin" -q synth --out "$work/vid" --size 480x360 --seed 5 --video sweep.mp4 --video-seconds 6 --video-fps 10 >/dev/null ||
  bad "synth --video"
visit=$(curl -s -o /dev/null -w '%{redirect_url}' -b "$work/jar" -F csrf="$csrf" -F date=2026-12-22 -F side=left -F pose=rest \
  -F "photos=@$work/vid/sweep.mp4;filename=IMG_0001.MOV" "$base/patients/1/visits" | sed 's|.*/visits/||')
[[ $(db "SELECT kind || stored_name FROM uploads WHERE visit_id = '$visit'") == video*.mp4 ]] || bad "the video was not stored as a video"
result=$(wait_done "$visit" 240)
[[ $result == done && $(db "SELECT COUNT(*) FROM angles WHERE visit_id = '$visit'") == 14 ]] ||
  bad "the video visit ended $result: $(db "SELECT error FROM visits WHERE id = '$visit'")"
"$bin" serve --data "$data" --listen 127.0.0.1:0 >"$work/second.log" 2>&1 && bad "a second server on the same data folder started"
grep -q "another .handsplatter serve. is using this data folder" "$work/second.log" || bad "the second server's refusal: $(cat "$work/second.log")"
# A graceful stop: SIGTERM ends it with status 0.
kill -TERM "$server_pid"; wait "$server_pid"; rc=$?; server_pid=
[[ $rc == 0 ]] || bad "SIGTERM: exit $rc"
# HTTPS: the session cookie is Secure, plain HTTP is not answered.
openssl req -x509 -newkey rsa:2048 -nodes -keyout "$work/key.pem" -out "$work/cert.pem" -days 2 -subj /CN=localhost 2>/dev/null
"$bin" serve --data "$data" --listen 127.0.0.1:0 --tls-cert "$work/cert.pem" --tls-key "$work/key.pem" >"$work/tls.log" 2>&1 &
server_pid=$!
for _ in $(seq 100); do port=$(sed -n 's|.*listening on https://127.0.0.1:\([0-9]*\)/.*|\1|p' "$work/tls.log"); [[ -n $port ]] && break; sleep 0.1; done
curl -sk -i -d "user=admin&password=fault+test+password" "https://127.0.0.1:$port/login" | grep -qi "^set-cookie:.*; Secure" ||
  bad "no Secure session cookie over HTTPS"
[[ $(curl -s -o /dev/null -w '%{http_code}' "http://127.0.0.1:$port/login") == 000 ]] || bad "plain HTTP was answered on the HTTPS port"
kill -TERM "$server_pid"; wait "$server_pid"; server_pid=
echo "{\"faults\": $faults, \"completed_visits_lost\": $lost_visits, \"uploaded_files\": ${files_after% *}, \"files_damaged_or_lost\": ${files_after#* }}"
exit $fail
