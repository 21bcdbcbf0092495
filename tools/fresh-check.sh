#!/usr/bin/env bash
# Runs a README command (tools/test.sh or tools/run.sh) on a brand-new minimal Debian 12 root, to check
# that tools/setup.sh installs what the build, the tests and the main job need. Not part of CI.
set -euo pipefail

usage() {
  cat <<'EOF'
Usage: tools/fresh-check.sh [options] test|run [ARGS...]

Builds a minimal Debian 12 (bookworm, minbase) root with debootstrap from this machine's apt sources,
clones this repository's committed HEAD into it (uncommitted changes are NOT tested: commit first),
and runs tools/test.sh or tools/run.sh ARGS there as root, as on a fresh machine with nothing but the
clone. Prints the wall time of each phase, the package counts, the disk used and the log's tail, and
exits with the command's status. Mounts are undone and the root removed whatever happens.

For anyone changing tools/setup.sh or the dependencies of CMakeLists.txt. Needs root, debootstrap
(apt-get install debootstrap), git and about 8 GB free under DIR; takes 30-60 min for `test`.

Options:
  --dir DIR       work directory (default /var/tmp/tudp-fresh): DIR/root is the root, made anew on
                  every run; DIR/cache keeps downloaded packages between runs (delete it to measure
                  downloads); DIR/logs keeps the logs and summaries
  --ref REF       the commit to clone (default HEAD)
  --without PKG   drop PKG from the clone's tools/setup.sh first (repeatable), to see that it is needed
  --mirror URL    the Debian mirror for debootstrap (default: the machine's bookworm source)
  --keep          leave DIR/root (unmounted) for inspection, e.g. `chroot DIR/root bash`
  --tail N        lines of the log to print at the end (default 30)
  -h, --help      this text

JOBS (build jobs; default: the core count) is passed to the command. Run it at low priority on a
shared machine: `nice -n 19 tools/fresh-check.sh test`.
EOF
}

die() { echo "fresh-check: $*" >&2; exit 1; }
say() { echo "fresh-check: $*"; }
mmss() { printf '%dm%02ds' $(($1 / 60)) $(($1 % 60)); }

# everything runs inside main, which bash reads whole before it starts: editing this file while a
# check runs (an hour) cannot break the check
main() {
  suite=bookworm
  dir=/var/tmp/tudp-fresh
  ref=HEAD
  mirror=
  keep=0
  tail_lines=30
  without=()
  while [ $# -gt 0 ]; do
    case $1 in
      --dir) [ $# -ge 2 ] || die "--dir needs a directory"; dir=$2; shift 2 ;;
      --ref) [ $# -ge 2 ] || die "--ref needs a commit"; ref=$2; shift 2 ;;
      --without) [ $# -ge 2 ] || die "--without needs a package"; without+=("$2"); shift 2 ;;
      --mirror) [ $# -ge 2 ] || die "--mirror needs a URL"; mirror=$2; shift 2 ;;
      --keep) keep=1; shift ;;
      --tail) [[ ${2:-} =~ ^[0-9]+$ ]] || die "--tail needs a number"; tail_lines=$2; shift 2 ;;
      -h|--help) usage; exit 0 ;;
      test|run) break ;;
      *) usage >&2; echo >&2; die "unknown argument '$1': expected options, then test or run" ;;
    esac
  done
  [ $# -ge 1 ] || { usage >&2; echo >&2; die "expected a command: test or run"; }
  command=$1
  shift
  [ "$command" = run ] || [ $# -eq 0 ] || die "test takes no arguments (tools/test.sh has none)"

  [ "$(id -u)" -eq 0 ] || die "needs root (debootstrap, chroot and mount): sudo $0 ..."
  command -v debootstrap >/dev/null || die "debootstrap is missing: apt-get install debootstrap"
  command -v git >/dev/null || die "git is missing: apt-get install git"
  command -v flock >/dev/null || die "flock is missing: apt-get install util-linux"

  src=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
  commit=$(git -C "$src" rev-parse --verify --quiet "$ref^{commit}") || die "'$ref' is not a commit of $src"
  if [ "$ref" = HEAD ] && [ -n "$(git -C "$src" status --porcelain --untracked-files=no)" ]; then
    say "note: $src has uncommitted changes; they are not tested (HEAD is)"
  fi

  # ---- the machine's apt sources ----------------------------------------------------------------------

  # Prints "URI SUITE COMPONENT..." for every enabled binary source of the machine, one-line (.list) and
  # deb822 (.sources) formats.
  apt_sources() {
    local f
    for f in /etc/apt/sources.list /etc/apt/sources.list.d/*.list; do
      [ -f "$f" ] || continue
      sed -E -e 's/#.*//' -e 's/\[[^]]*\]//' "$f" |
        awk '$1 == "deb" && NF >= 3 { $1 = ""; sub(/^ +/, ""); print }'
    done
    for f in /etc/apt/sources.list.d/*.sources; do
      [ -f "$f" ] || continue
      awk '
        function flush(  n, m, i, j, U, S) {
          if (F["types"] ~ /(^| )deb( |$)/ && tolower(F["enabled"]) != "no") {
            n = split(F["uris"], U, " "); m = split(F["suites"], S, " ")
            for (i = 1; i <= n; i++) for (j = 1; j <= m; j++) print U[i], S[j], F["components"]
          }
          delete F; key = ""
        }
        /^[ \t]*#/ { next }
        /^[ \t]*$/ { flush(); next }
        /^[ \t]/ { if (key != "") { v = $0; gsub(/^[ \t]+|[ \t]+$/, "", v); F[key] = F[key] " " v }; next }
        {
          key = tolower($0); sub(/:.*/, "", key)
          v = $0; sub(/^[^:]*:[ \t]*/, "", v); sub(/[ \t]+$/, "", v); F[key] = v
        }
        END { flush() }' "$f"
    done
  }

  sources=$(apt_sources | awk -v s="$suite" '$1 ~ /^https?:\/\// && ($2 == s || index($2, s "-") == 1 || index($2, s "/") == 1)' | sort -u)
  if [ -z "$mirror" ]; then
    mirror=$(awk -v s="$suite" '$2 == s { print $1; exit }' <<<"$sources")
    [ -n "$mirror" ] || die "no '$suite' source in /etc/apt/sources.list or /etc/apt/sources.list.d/; pass --mirror URL"
  fi
  [ -n "$sources" ] || sources="$mirror $suite main"
  include=()
  if grep -q '^https://' <<<"$mirror"$'\n'"$sources"; then
    include=(--include=ca-certificates)  # apt needs the CA certificates for https sources
  fi

  # ---- the work directory and its clean-up -----------------------------------------------------------

  mkdir -p "$dir"
  dir=$(cd "$dir" && pwd)
  root=$dir/root
  marker=.tudp-fresh-check  # in every root this script made; nothing else is ever deleted
  mkdir -p "$dir/cache/debootstrap" "$dir/cache/apt/partial" "$dir/logs"
  exec 9>"$dir/lock"
  flock -n 9 || die "another fresh check is running or removing its root in $dir; try again later"

  # mount points at or under the root, deepest first
  mounts_under() {
    awk -v r="$root" '{ m = $5; gsub(/\\040/, " ", m); if (m == r || index(m, r "/") == 1) print m }' \
      /proc/self/mountinfo | sort -r
  }

  unmount_all() {
    local m
    while IFS= read -r m; do
      [ -n "$m" ] || continue
      umount "$m" 2>/dev/null || umount -l "$m" || echo "fresh-check: cannot unmount $m" >&2
    done < <(mounts_under)
    [ -z "$(mounts_under)" ]
  }

  # ends the processes left inside the root (all started by this check), by their id
  kill_root_processes() {
    local sig p pids
    for sig in TERM KILL; do
      pids=()
      for p in /proc/[0-9]*; do
        [ "$(readlink "$p/root" 2>/dev/null)" = "$root" ] && pids+=("${p#/proc/}")
      done
      [ ${#pids[@]} -gt 0 ] || return 0
      kill "-$sig" "${pids[@]}" 2>/dev/null || true
      sleep 2
    done
  }

  remove_root() {
    [ -e "$root" ] || return 0
    [ -f "$root/$marker" ] || die "$root exists but was not made by fresh-check; remove it yourself"
    unmount_all || die "cannot unmount everything under $root; see: grep $root /proc/self/mountinfo"
    rm -rf --one-file-system "$root"
  }

  cleanup() {
    local rc=$?
    trap - EXIT INT TERM HUP
    if [ "${made_root:-0}" -eq 1 ] && [ -d "$root" ]; then
      kill_root_processes
      if ! unmount_all; then
        echo "fresh-check: left $root in place: something under it is still mounted" >&2
        rc=1
      elif [ "$keep" -eq 1 ]; then
        say "kept $root (unmounted); inspect with: chroot $root bash (mount proc first if needed)"
      else
        say "removing $root"
        rm -rf --one-file-system "$root"
      fi
    fi
    exit "$rc"
  }
  trap cleanup EXIT
  trap 'exit 130' INT
  trap 'exit 143' TERM
  trap 'exit 129' HUP

  # ---- the fresh root --------------------------------------------------------------------------------

  stamp=$(date +%Y%m%d-%H%M%S)
  log=$dir/logs/$stamp-$command.log
  summary=$dir/logs/$stamp-$command.summary
  t_start=$EPOCHSECONDS

  remove_root
  mkdir "$root"
  made_root=1
  touch "$root/$marker"

  say "commit $(git -C "$src" log -1 --format='%h %s' "$commit" | cut -c1-80)"
  say "debootstrap --variant=minbase $suite into $root (log: $log.debootstrap)"
  if ! debootstrap --variant=minbase --cache-dir="$dir/cache/debootstrap" "${include[@]}" \
      "$suite" "$root" "$mirror" >"$log.debootstrap" 2>&1; then
    tail -n 20 "$log.debootstrap" >&2
    die "debootstrap failed (log: $log.debootstrap)"
  fi
  t_bootstrapped=$EPOCHSECONDS

  # apt sources of the machine (the bookworm ones), name resolution, a clean /dev, proc, sys, the cache
  awk '{ printf "deb %s %s", $1, $2; for (i = 3; i <= NF; i++) printf " %s", $i; print "" }' \
    <<<"$sources" >"$root/etc/apt/sources.list"
  rm -f "$root/etc/resolv.conf"
  cp -L /etc/resolv.conf "$root/etc/resolv.conf"
  mount -t proc proc "$root/proc"
  mount -t sysfs sysfs "$root/sys"
  mount -t tmpfs -o mode=0755,nosuid tmpfs "$root/dev"
  mknod -m 666 "$root/dev/null" c 1 3
  mknod -m 666 "$root/dev/zero" c 1 5
  mknod -m 666 "$root/dev/full" c 1 7
  mknod -m 666 "$root/dev/random" c 1 8
  mknod -m 666 "$root/dev/urandom" c 1 9
  mknod -m 666 "$root/dev/tty" c 5 0
  ln -s /proc/self/fd "$root/dev/fd"
  ln -s /proc/self/fd/0 "$root/dev/stdin"
  ln -s /proc/self/fd/1 "$root/dev/stdout"
  ln -s /proc/self/fd/2 "$root/dev/stderr"
  mkdir -m 1777 "$root/dev/shm"
  mkdir "$root/dev/pts"
  mount -t devpts -o newinstance,ptmxmode=0666,mode=0620 devpts "$root/dev/pts"  # apt's terminal log
  ln -s pts/ptmx "$root/dev/ptmx"
  mount --bind "$dir/cache/apt" "$root/var/cache/apt/archives"

  # the project: a clone of the commit, nothing else of this machine's checkout
  clone=/root/tudp-bench
  git clone -q --no-checkout --no-hardlinks "$src" "$root$clone"
  git -C "$root$clone" -c advice.detachedHead=false checkout -q "$commit"
  for p in "${without[@]}"; do
    re=$(sed 's/[][\.*^$+?(){}|/]/\\&/g' <<<"$p")
    cp "$root$clone/tools/setup.sh" "$root/setup.sh.orig"
    sed -i -E "/^packages=\(/,/^\)/ s/(^|[[:space:]])$re([[:space:]]|$)/\1\2/" "$root$clone/tools/setup.sh"
    cmp -s "$root/setup.sh.orig" "$root$clone/tools/setup.sh" && die "--without $p: not in tools/setup.sh's list"
    rm "$root/setup.sh.orig"
    say "dropped $p from the clone's tools/setup.sh"
  done

  count_packages() { chroot "$root" dpkg-query -W -f='${db:Status-Abbrev}\n' | grep -c '^ii'; }
  packages_before=$(count_packages)

  # ---- the command -----------------------------------------------------------------------------------

  chroot_env=(env -i HOME=/root LANG=C.UTF-8 TERM=dumb PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin)
  [ -z "${JOBS:-}" ] || chroot_env+=(JOBS="$JOBS")
  touch "$root/.command-start"
  t_command=$EPOCHSECONDS
  say "tools/$command.sh${*:+ $*} in the root, started $(date +%H:%M:%S) (log: $log)"
  # in the background, so that a signal to this script runs the clean-up at once (which ends the command)
  (
    set +e
    chroot "$root" "${chroot_env[@]}" bash -c 'cd "$0" && exec bash "tools/$1.sh" "${@:2}"' \
      "$clone" "$command" "$@" </dev/null 2>&1 |
      while IFS= read -r line || [ -n "$line" ]; do
        line=${line%$'\r'}  # a progress bar redrawn with carriage returns: its last state, as a terminal shows it
        printf '%5d %s\n' $((EPOCHSECONDS - t_command)) "${line##*$'\r'}"
      done >"$log"
    exit "${PIPESTATUS[0]}"
  ) &
  rc=0
  wait $! || rc=$?
  t_end=$EPOCHSECONDS

  # ---- the figures -----------------------------------------------------------------------------------

  # phases from the log's time stamps (seconds since the command started): set-up (apt and configure)
  # until the first build line, the build until the last, then the tests or the main job
  build_re='^ *[0-9]+ \[ *[0-9]+%\]'
  first_build=$(grep -m1 -E "$build_re" "$log" | awk '{ print $1 }' || true)
  last_build=$(grep -E "$build_re" "$log" | tail -n 1 | awk '{ print $1 }' || true)
  elapsed=$((t_end - t_command))
  packages_after=$(count_packages)
  system_kib=$(cd "$root" && du -sx --block-size=1K --exclude="./${clone#/}" --exclude=./var/cache/apt/archives . | cut -f1)
  clone_kib=$(du -sx --block-size=1K "$root$clone" | cut -f1)
  cache_kib=$(du -sx --block-size=1K "$dir/cache/apt" | cut -f1)
  size() { awk -v k="$1" 'BEGIN { if (k < 1048576) printf "%d MiB", k / 1024; else printf "%.2f GiB", k / 1048576 }'; }
  changed=$(cd "$root$clone" && find results -type f -newer "$root/.command-start" 2>/dev/null | sort || true)
  label=tests
  [ "$command" = test ] || label="main job"
  {
    echo "---- fresh-check $command: $( [ "$rc" -eq 0 ] && echo PASSED || echo "FAILED (exit code $rc)")"
    echo "commit:            $(git -C "$src" log -1 --format='%h %s' "$commit" | cut -c1-90)"
    [ ${#without[@]} -eq 0 ] || echo "dropped packages:  ${without[*]}"
    echo "machine:           $(nproc) cores ($(awk -F': ' '/^model name/ { print $2; exit }' /proc/cpuinfo)), $(awk '/^MemTotal/ { printf "%.1f GiB", $2 / 1048576 }' /proc/meminfo), load average at the end $(cut -d' ' -f1-3 /proc/loadavg)"
    echo "debootstrap:       $(mmss $((t_bootstrapped - t_start))) (minbase: $packages_before packages)"
    if [ -n "$first_build" ]; then
      echo "set-up:            $(mmss "$first_build") (tools/setup.sh and cmake's configure)"
      echo "build:             $(mmss $((last_build - first_build)))"
      echo "$(printf '%-19s' "$label:")$(mmss $((elapsed - last_build)))"
    else
      echo "set-up:            failed before the build, after $(mmss "$elapsed")"
    fi
    echo "$(printf '%-19s' "tools/$command.sh:")$(mmss "$elapsed"); the whole check $(mmss $((t_end - t_start)))"
    echo "packages:          $packages_before after debootstrap, $packages_after after the command (+$((packages_after - packages_before)))"
    grep -m2 -E 'Need to get|After this operation' "$log" | sed -E 's/^ *[0-9]+ /apt:               /' || true
    echo "disk:              system $(size "$system_kib") (the root without the clone and apt's download cache), clone with its build $(size "$clone_kib"); download cache $(size "$cache_kib")"
    if [ -n "$changed" ]; then
      echo "written under results/: $(wc -l <<<"$changed") files: $(tr '\n' ' ' <<<"$changed" | cut -c1-300)"
    fi
    # the verdict of ctest; on a failure, the first errors of CMake, make or the compiler
    grep -E '^ *[0-9]+ ([0-9]+% tests passed|The following tests FAILED)' "$log" | sed -E 's/^ *[0-9]+ /                   /' || true
    if [ "$rc" -ne 0 ]; then
      grep -E 'CMake Error|Could NOT find|No rule to make target|:[0-9]+:[0-9]+: (fatal )?error:|E: ' "$log" |
        head -n 6 | sed -E 's/^ *[0-9]+ +/                   /' || true
    fi
    echo "log:               $log"
    echo "---- the log's last $tail_lines lines (seconds since tools/$command.sh started, then the line)"
    tail -n "$tail_lines" "$log"
  } | tee "$summary"
  exit "$rc"
}

main "$@"; exit
