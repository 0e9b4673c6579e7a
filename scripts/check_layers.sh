#!/usr/bin/env bash
# The layering (README "Map of the folders"): each folder includes only the folders below it.
# Prints every include that breaks it (file:line, the include, the rule) and exits 1; silent
# and 0 when the tree holds. `scripts/check_layers.sh DIR` checks another tree (the test).
set -euo pipefail
root="${1:-$(cd "$(dirname "$0")/.." && pwd)}"
cd "$root"
# folder: the top-level folders its sources may include (besides itself).
declare -A allowed=(
  [core]=""
  [data]="core"
  [scene]="core data"
  [model]="core data"
  [train]="core data model"
  [infer]="core data scene model"
  [agent]="core data scene"
  [eval]="core data scene"
  [experiments]="core data scene eval"
  [bench]="core data scene model train infer agent eval experiments"
)
# Within data/: motion and audio are side by side; retarget, export and smpl on motion; dataset
# above motion, audio and smpl.
declare -A allowed_data=([motion]="" [audio]="" [dataset]="motion audio smpl" [retarget]="motion" [export]="motion" [smpl]="motion")
bad=0
for folder in "${!allowed[@]}"; do
  [ -d "$folder" ] || continue
  while IFS=: read -r file line text; do
    inc=$(sed -n 's/.*#include "\([^"]*\)".*/\1/p' <<<"$text")
    [ -n "$inc" ] || continue
    top=${inc%%/*}
    [ "$top" = "$inc" ] && continue  # a file beside it, no folder
    case " $folder ${allowed[$folder]} " in
      *" $top "*) ;;
      *)
        [ -d "$top" ] || continue  # not one of ours (a vendored path)
        echo "$file:$line: includes \"$inc\": $folder/ may include only ${allowed[$folder]:-nothing} below it"
        bad=1
        continue
        ;;
    esac
    if [ "$folder" = data ] && [ "$top" = data ]; then
      here=$(cut -d/ -f2 <<<"$file") there=$(cut -d/ -f2 <<<"$inc")
      [ "$here" = "$there" ] || [ "$there" = feature_matrix.h ] && continue
      case " ${allowed_data[$here]:-} " in
        *" $there "*) ;;
        *)
          echo "$file:$line: includes \"$inc\": data/$here/ may include only ${allowed_data[$here]:-nothing} of data/"
          bad=1
          ;;
      esac
    fi
  done < <(grep -rn --include='*.h' --include='*.cpp' '#include "' "$folder" || true)
done
# Nothing below the commands includes them.
while IFS=: read -r file line text; do
  echo "$file:$line: includes app/: only app/ and the tests may"
  bad=1
done < <(grep -rn --include='*.h' --include='*.cpp' '#include "app/' \
  core data scene model train infer agent eval experiments bench 2>/dev/null || true)
exit $bad
