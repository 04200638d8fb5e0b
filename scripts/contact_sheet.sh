#!/usr/bin/env bash
# A contact sheet of synthetic captures: per capture one row of four photos (the first view, one
# third and two thirds along the arc, the last), turned upright by their EXIF orientation and
# labelled with the subject's hand model, pose, anatomy and setting from truth/capture.json.
#
#   scripts/contact_sheet.sh OUT.jpg CAPTURE [CAPTURE ...]
#
# Needs ImageMagick (convert, montage) and python3.
set -euo pipefail
[[ $# -ge 2 ]] || { echo "usage: scripts/contact_sheet.sh OUT.jpg CAPTURE..." >&2; exit 2; }
out=$1; shift
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
tiles=()
for cap in "$@"; do
  [[ -f $cap/truth/capture.json ]] || { echo "contact_sheet.sh: $cap/truth/capture.json missing" >&2; exit 1; }
  mapfile -t photos < <(find "$cap/images" -maxdepth 1 -type f | sort)
  n=${#photos[@]}
  ((n > 0)) || { echo "contact_sheet.sh: no photos in $cap/images" >&2; exit 1; }
  label=$(python3 - "$cap/truth/capture.json" <<'PY'
import json, sys
c = json.load(open(sys.argv[1]))
r = c.get("realism", {})
s = r.get("setting", {})
sleeve = "sleeve" if s.get("sleeve_from_mm") is not None else "bare wrist"
print(f'{c["subject"]}: {c.get("model", "webxr")} hand model, {c["pose"]}, {c["hand"]} hand, tone {c["skin_tone"]}, size {c["subject_scale"]:.2f}, '
      f'anatomy {c.get("anatomy_source", "default")}; {r.get("realism", "studio")}: '
      f'{s.get("background", "wood")}, {s.get("lighting", "ceiling")}, {sleeve}, '
      f'{c["arc"]["focal_35mm"]:.0f} mm')
PY
)
  row=()
  for k in 0 $((n / 3)) $((2 * n / 3)) $((n - 1)); do
    tile=$tmp/$(basename "$cap")_$k.png
    convert "${photos[$k]}" -auto-orient -resize 400x300 "$tile"
    row+=("$tile")
  done
  montage "${row[@]}" -tile 4x1 -geometry +2+2 "$tmp/row.png"
  convert "$tmp/row.png" -gravity north -background white -splice 0x22 -font DejaVu-Sans -pointsize 15 \
    -annotate +0+3 "$label" "$tmp/$(basename "$cap")_row.png"
  tiles+=("$tmp/$(basename "$cap")_row.png")
done
convert "${tiles[@]}" -append -quality 85 "$out"
echo "wrote $out"
