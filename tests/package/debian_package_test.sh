#!/bin/bash
# The Debian package works as installed: built with CPack from the build tree, extracted with
# dpkg-deb into a temporary root T, its koopinv runs a study into a report, with the drawing
# module found through the binary's RUNPATH ($ORIGIN/../lib/koopinv), in a user's environment
# (no DISPLAY, no QT_QPA_PLATFORM, no LD_LIBRARY_PATH, no build tree).
#
#   debian_package_test.sh CPACK BUILD_DIR
#
# Checks:
#   - Depends names the package of every library the binary and the drawing module link, and of
#     the OSMesa the module opens with dlopen (the soname compiled into it); Qt 6, OSMesa,
#     poppler and SQLite among them
#   - T/usr/bin/koopinv run paper-nominal --db T/x.sqlite --out T/o stores run 1 and writes a
#     report.pdf with pages, text and ink, and every figure as a PNG image; the module loaded is
#     the one in T
#   - the man page is there, from the help: every command of koopinv --help has its section
#   - the bash completion is there and, sourced in a plain bash, completes the commands (those
#     koopinv itself accepts), a built-in study name, a subcommand, an option's values and the
#     run id just stored
#
# Exit codes: 0 passed, 1 failed, 77 skipped (not a Debian system: no dpkg-deb).
# SPDX-License-Identifier: GPL-3.0-or-later
set -uo pipefail

if [ "$#" -ne 2 ]; then
  echo "usage: debian_package_test.sh CPACK BUILD_DIR" >&2
  exit 2
fi
cpack=$1
build_dir=$(realpath "$2")

fail() {
  echo "FAIL: $*" >&2
  exit 1
}

command -v dpkg-deb >/dev/null 2>&1 || { echo "SKIP: dpkg-deb not found: not a Debian system"; exit 77; }
for tool in dpkg-shlibdeps:dpkg-dev file:file readelf:binutils pdfinfo:poppler-utils pdftoppm:poppler-utils \
  pdftotext:poppler-utils; do
  command -v "${tool%%:*}" >/dev/null 2>&1 ||
    fail "${tool%%:*} not found: install ${tool#*:} (make test does)"
done
[ -f "$build_dir/CPackConfig.cmake" ] || fail "$build_dir/CPackConfig.cmake: not a configured build tree"
[ -f "$build_dir/man/koopinv.1.gz" ] ||
  fail "$build_dir/man/koopinv.1.gz: the build made no man page (configure with help2man installed, -DKOOPINV_MAN_PAGE=ON)"

dir=$(mktemp -d /tmp/koopinv-deb.XXXXXX) || fail "cannot create a temporary folder"
trap 'rm -rf "$dir"' EXIT
T=$dir/root

# ---- The package.
"$cpack" --config "$build_dir/CPackConfig.cmake" -B "$dir/package" >"$dir/cpack.log" 2>&1 ||
  { cat "$dir/cpack.log"; fail "cpack failed"; }
debs=("$dir"/package/koopinv_*.deb)
if [ "${#debs[@]}" -ne 1 ] || [ ! -f "${debs[0]}" ]; then
  cat "$dir/cpack.log"
  fail "cpack made no single koopinv_*.deb"
fi
deb=${debs[0]}
echo "package: $(basename "$deb"), $(stat -c %s "$deb") bytes"
dpkg-deb -x "$deb" "$T" || fail "dpkg-deb -x $deb failed"
depends=$(dpkg-deb -f "$deb" Depends) || fail "the package has no control file"
echo "Depends: $depends"
binary=$T/usr/bin/koopinv
module=$T/usr/lib/koopinv/libkoopinv-render.so
[ -x "$binary" ] || fail "the package holds no executable usr/bin/koopinv"
[ -f "$module" ] || fail "the package holds no usr/lib/koopinv/libkoopinv-render.so"

# ---- Depends: the package of each library, as the system resolves it.
# The package names of Depends, one a line (alternatives "a | b" each).
depends_names=$(tr ',|' '\n' <<<"$depends" | sed 's/^ *//; s/[ :].*//' | grep -v '^$')
depends_on() { # PACKAGE: is it in Depends?
  grep -qxF -- "$1" <<<"$depends_names"
}
package_of() { # PATH: the Debian package holding the file, or nothing
  local path owner
  for path in "$1" "$(realpath "$1")"; do
    owner=$(dpkg-query -S "$path" 2>/dev/null | head -n 1) && [ -n "$owner" ] && { echo "${owner%%:*}"; return; }
  done
}
for elf in "$binary" "$module"; do
  needed=$(readelf -d "$elf" | sed -n 's/.*(NEEDED).*\[\(.*\)\]/\1/p')
  [ -n "$needed" ] || fail "$elf: readelf finds no NEEDED entry"
  for soname in $needed; do
    # "libX.so.1 => /path (0x...)", or "/path/ld-linux-x86-64.so.2 (0x...)" for the loader.
    path=$(ldd "$elf" | awk -v name="$soname" '($1 == name && $3 ~ /^\//) { print $3; exit }
                                              (substr($1, 1, 1) == "/" && substr($1, length($1) - length(name)) == "/" name) { print $1; exit }')
    [ -n "$path" ] || fail "$(basename "$elf") needs $soname, which ldd does not resolve"
    package=$(package_of "$path")
    [ -n "$package" ] || fail "$(basename "$elf") needs $path, which no Debian package holds"
    depends_on "$package" || fail "$(basename "$elf") needs $soname of $package, missing from Depends: $depends"
  done
done
osmesa=$(grep -ao 'libOSMesa\.so\.[0-9][0-9]*' "$module" | head -n 1)
[ -n "$osmesa" ] || fail "the drawing module names no libOSMesa.so.N to open"
osmesa_path=$(/sbin/ldconfig -p | awk -v name="$osmesa" '$1 == name { print $NF; exit }')
[ -n "$osmesa_path" ] || fail "$osmesa, which the module opens, is not in the linker's cache"
osmesa_package=$(package_of "$osmesa_path")
[ -n "$osmesa_package" ] || fail "no Debian package holds $osmesa_path"
depends_on "$osmesa_package" ||
  fail "the module opens $osmesa (package '${osmesa_package}'), missing from Depends: $depends"
for pattern in libqt6core6 libqt6gui6 libqt6widgets6 'libosmesa[0-9]+' 'libpoppler-qt6-[0-9]+' 'libsqlite3-[0-9]+'; do
  grep -Eqx -- "$pattern" <<<"$depends_names" || fail "Depends lacks $pattern: $depends"
done

# ---- The installed koopinv, run as a user runs it, from T.
user_env=(env -i "PATH=$T/usr/bin:/usr/bin:/bin" "HOME=$dir/home" LANG=C.UTF-8)
mkdir -p "$dir/home"
(cd "$T" && "${user_env[@]}" LD_DEBUG=libs LD_DEBUG_OUTPUT="$dir/ld" \
  "$binary" run paper-nominal --db "$T/x.sqlite" --out "$T/o" >"$dir/run.out" 2>"$dir/run.err") ||
  { cat "$dir/run.out" "$dir/run.err"; fail "koopinv run paper-nominal failed (exit $?)"; }
grep -q "stored as run 1 in $T/x.sqlite" "$dir/run.out" || { cat "$dir/run.out"; fail "run 1 was not stored in $T/x.sqlite"; }
# ld.so's own record of what it initialised: the module of T, through the RUNPATH.
grep -hq "calling init: $T/usr/bin/../lib/koopinv/libkoopinv-render.so" "$dir"/ld.* ||
  fail "the module loaded is not $T/usr/lib/koopinv/libkoopinv-render.so: $(grep -h 'calling init:.*render' "$dir"/ld.*)"
report=$T/o/paper-nominal-1
pdf=$report/report.pdf
[ -f "$pdf" ] || { ls -R "$T/o"; fail "no $pdf"; }
pages=$(pdfinfo "$pdf" | awk '$1 == "Pages:" { print $2 }')
[ "${pages:-0}" -gt 0 ] 2>/dev/null || fail "$pdf: pdfinfo finds no pages"
pdftotext -f 1 -l 1 "$pdf" - | grep -q "koopinv report: paper-nominal" || fail "$pdf: page 1 has not the report's title as text"
# Page 1 at 30 dpi in grey: a page drawn has hundreds of dark pixels (its text), a blank none.
pdftoppm -r 30 -gray -f 1 -l 1 "$pdf" "$dir/page" || fail "pdftoppm cannot rasterise $pdf"
dark=$(LC_ALL=C tr -d '\200-\377' <"$dir/page-1.pgm" | wc -c)
[ "$dark" -gt 100 ] || fail "$pdf: page 1 rasterises with $dark dark bytes (header included): blank"
figures=0
for figure in "$report"/fig*.pdf; do
  [ -f "$figure" ] || continue
  png=${figure%.pdf}.png
  file -b "$png" | grep -Eq '^PNG image data, [1-9][0-9]* x [1-9][0-9]*' || fail "$png: not a PNG image: $(file -b "$png")"
  figures=$((figures + 1))
done
[ "$figures" -ge 3 ] || fail "$report: $figures figures, expected the paper's 3"
echo "report: $pages pages, $figures figures as PDF and PNG"

# ---- The man page.
man=$T/usr/share/man/man1/koopinv.1.gz
[ -f "$man" ] || fail "the package holds no usr/share/man/man1/koopinv.1.gz"
roff=$(gzip -dc "$man") || fail "$man: not gzip"
grep -q '^\.TH KOOPINV "1"' <<<"$roff" || fail "$man: no .TH KOOPINV 1 header"
commands=$("$binary" --help | sed -n 's/^  \([a-z][a-z-]*\).*/\1/p' | sort -u)
[ -n "$commands" ] || fail "koopinv --help lists no command"
for command in $commands; do
  grep -qxF ".SS \"koopinv ${command//-/\\-}\"" <<<"$roff" || fail "$man: no section for koopinv $command"
done

# ---- The bash completion, in a plain bash (no bash-completion package).
completion=$T/usr/share/bash-completion/completions/koopinv
[ -f "$completion" ] || fail "the package holds no usr/share/bash-completion/completions/koopinv"
complete_words() { # WORD...: what completing the last word offers, one a line
  # shellcheck disable=SC2016 # the script is the inner bash's
  (cd "$T" && "${user_env[@]}" bash --norc --noprofile -c '
    source "$1" || exit 1
    complete -p koopinv | grep -q -- "-F _koopinv" || { echo "no complete -F _koopinv koopinv" >&2; exit 1; }
    shift
    COMP_WORDS=("$@"); COMP_CWORD=$(($# - 1))
    _koopinv
    printf "%s\n" "${COMPREPLY[@]}"' bash "$completion" koopinv "$@")
}
expect_words() { # EXPECTED WORD...: completing WORD... offers exactly EXPECTED (sorted, one a line)
  local expected=$1 got
  shift
  got=$(complete_words "$@" | sort) || fail "completing 'koopinv $*' failed"
  [ "$got" = "$expected" ] || fail "completing 'koopinv $*' offers [${got//$'\n'/ }], expected [${expected//$'\n'/ }]"
}
# The commands koopinv accepts, as its error for an unknown one names them, and help.
accepted=$("$binary" help no-such-command 2>&1 | sed -n 's/.*(expected \(.*\))$/\1/p' | sed 's/ or /, /; s/, /\n/g')
[ -n "$accepted" ] || fail "koopinv help no-such-command names no expected command"
expect_words "$(printf '%s\nhelp\n' "$accepted" | sort)" ""
expect_words "paper-nominal" run paper-n
expect_words "$(printf 'diff\ndelete\n' | sort)" runs d
expect_words "$(printf 'all\npdf\npng\n')" report --format ""
expect_words "1" runs show --db "$T/x.sqlite" ""
# studies show: the built-in studies that koopinv studies show prints (not the names of several).
studies=$(for name in $("$binary" studies | awk '{ print $1 }'); do
  "$binary" studies show "$name" >/dev/null 2>&1 && echo "$name"
done | sort)
[ -n "$studies" ] || fail "koopinv studies show prints none of the studies koopinv studies lists"
expect_words "$studies" studies show ""
echo "completion: commands, studies, subcommands, option values and run ids"
echo "PASS"
