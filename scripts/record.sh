#!/usr/bin/env bash
# Renders a closed-loop scenario run to a video, headless.
#
#   scripts/record.sh SCENARIO.yaml OUT.mp4 [--gif OUT.gif] [--gif-start S] [--gif-duration S]
#                     [--gif-width PX] [--gif-fps N] [--keep-run DIR]
#                     [-- LEGGED_NMPC_RECORD_ARGS...]
#
# 1. installs what is missing (Debian packages, including xvfb, GLFW and ffmpeg);
# 2. builds with colcon if the tools are not installed yet or the sources are newer (as
#    scripts/scenario.sh does);
# 3. runs the scenario with legged_nmpc_run into a temporary directory (or --keep-run DIR):
#    log.csv holds the ground-truth base pose and joint angles at 100 Hz;
# 4. replays the log in MuJoCo, renders 1280x720 frames offscreen under Xvfb with a camera that
#    follows the base, and encodes them (30 fps, H.264) with ffmpeg: legged_nmpc_record;
# 5. with --gif, cuts a small looping GIF out of the video (default 4 s from t = 3 s, 480 px
#    wide, 10 fps, 64 colours; palettegen/paletteuse keep it small and clean).
# Arguments after `--` go to legged_nmpc_record (e.g. --azimuth 90 --distance 3 --no-overlay).
# A run in which the robot falls is still recorded (the video ends at the fall), with a warning.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"

usage() {
  sed -n '4,6p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'
}

if [ $# -lt 2 ]; then
  usage >&2
  exit 2
fi
scenario="$(realpath -m "$1")"
out="$(realpath -m "$2")"
shift 2
gif=""
gif_start=3
gif_duration=4
gif_width=480
gif_fps=10
keep_run=""
record_args=()
while [ $# -gt 0 ]; do
  case "$1" in
    --gif) gif="$(realpath -m "$2")"; shift 2 ;;
    --gif-start) gif_start="$2"; shift 2 ;;
    --gif-duration) gif_duration="$2"; shift 2 ;;
    --gif-width) gif_width="$2"; shift 2 ;;
    --gif-fps) gif_fps="$2"; shift 2 ;;
    --keep-run) keep_run="$(realpath -m "$2")"; shift 2 ;;
    --) shift; record_args=("$@"); break ;;
    -h|--help) usage; exit 0 ;;
    *) echo "error: unexpected argument '$1'" >&2; usage >&2; exit 2 ;;
  esac
done
if [ ! -f "$scenario" ]; then
  echo "error: no scenario file '$scenario'" >&2
  exit 2
fi
mkdir -p "$(dirname "$out")"
[ -n "$gif" ] && mkdir -p "$(dirname "$gif")"

ensure_packages "${LEGGED_NMPC_PACKAGES[@]}"
# colcon installs into install/bin (--merge-install) or install/legged_nmpc/bin (isolated).
installed() {
  local dir
  for dir in "$REPO_ROOT/install/bin" "$REPO_ROOT/install/legged_nmpc/bin"; do
    if [ -x "$dir/$1" ]; then
      echo "$dir/$1"
      return 0
    fi
  done
  return 1
}
stale=0
for tool in legged_nmpc_run legged_nmpc_record; do
  if ! binary="$(installed "$tool")" || [ -n "$(find "$REPO_ROOT/include" "$REPO_ROOT/src" \
      "$REPO_ROOT/config" "$REPO_ROOT/urdf" -newer "$binary" -print -quit)" ]; then
    stale=1
  fi
done
if [ "$stale" -eq 1 ]; then
  colcon_build
fi
source_install
for tool in legged_nmpc_run legged_nmpc_record; do
  if ! command -v "$tool" >/dev/null 2>&1; then
    echo "error: $tool is not installed (did the build find MuJoCo and GLFW?)" >&2
    exit 2
  fi
done

if [ -n "$keep_run" ]; then
  run_dir="$keep_run"
  mkdir -p "$run_dir"
else
  run_dir="$(mktemp -d -t legged_nmpc_record.XXXXXX)"
  trap 'rm -rf "$run_dir"' EXIT
fi

echo "== running $(basename "$scenario")"
run_status=0
legged_nmpc_run --scenario "$scenario" --out "$run_dir" || run_status=$?
if [ "$run_status" -eq 1 ]; then
  echo "warning: the robot fell; the video ends at the fall" >&2
elif [ "$run_status" -ne 0 ]; then
  echo "error: legged_nmpc_run failed (exit $run_status)" >&2
  exit "$run_status"
fi

echo "== rendering $out"
# The screen only has to exist: frames are drawn into MuJoCo's offscreen buffer.
xvfb-run -a -s "-screen 0 1280x720x24" \
  legged_nmpc_record --log "$run_dir/log.csv" --out "$out" ${record_args[@]+"${record_args[@]}"}

if [ -n "$gif" ]; then
  echo "== cutting $gif (${gif_duration} s from t = ${gif_start} s, ${gif_width} px wide," \
    "${gif_fps} fps)"
  # One palette for the whole clip (stats_mode=diff: the colours of what moves) and ordered
  # dithering: no shimmering noise, and far smaller than error diffusion.
  filter="fps=${gif_fps},scale=${gif_width}:-2:flags=lanczos,split[a][b]"
  filter+=";[a]palettegen=max_colors=64:stats_mode=diff[p]"
  filter+=";[b][p]paletteuse=dither=bayer:bayer_scale=4:diff_mode=rectangle"
  ffmpeg -hide_banner -loglevel error -y -ss "$gif_start" -t "$gif_duration" -i "$out" \
    -vf "$filter" -loop 0 "$gif"
  echo "wrote $gif ($(du -h "$gif" | cut -f1))"
fi
