#!/usr/bin/env bash
# Install and uninstall libnspp as a package (docs/integrating.md).
#
#   tools/nspp_install.sh install NAME ARCHIVE NM "EXTRA_CFLAGS" VERSION [BIN...]
#   tools/nspp_install.sh uninstall
#   tools/nspp_install.sh config NM ARCHIVE       print the archive's configuration
#
# PREFIX and DESTDIR come from the environment (the Makefile exports them).
#
# install writes, under $DESTDIR$PREFIX:
#   lib/lib$NAME.a                                  the archive
#   include/nspp/*.h (NAME nspp) or include/$NAME/nspp/*.h (any other NAME)
#                                                   headers; config.h with the archive's
#                                                   configuration baked in
#   lib/pkgconfig/$NAME.pc                          Cflags carry the configuration's -D flags
#   lib/cmake/$NAME/${NAME}Config.cmake, ${NAME}ConfigVersion.cmake
#                                                   imported target $NAME::nspp
#   bin/*                                           the BIN files, if any
#   share/nspp/$NAME.manifest                       every file and every directory it created
# The configuration is read from the archive itself: the one configuration symbol its
# objects define (NSPP_CONFIG_SYMBOL, config.h). No symbol, or two different ones (objects
# built with different capacities in one archive), and nothing is installed.
#
# uninstall removes the files of every share/nspp/*.manifest under $DESTDIR$PREFIX, then
# the directories the installs created, when empty.
set -euo pipefail

die() { echo "nspp_install: $*" >&2; exit 2; }

# Configuration symbol field -> macro (the order of NSPP_CONFIG_NAME_ in config.h).
FIELDS="sites:NSPP_MAX_SITES vwide:NSPP_VORONOI_WIDE vcells:NSPP_VORONOI_CELLS glayers:NSPP_GRID_LAYERS
gwide:NSPP_GRID_WIDE faults:NSPP_AGENT_FAULT_MODEL cells:NSPP_GRID_MAX_CELLS robots:NSPP_MAX_ROBOTS
obstacles:NSPP_MAX_OBSTACLES polyv:NSPP_MAX_POLY_VERTICES movers:NSPP_MAX_MOVERS
moverpts:NSPP_MAX_MOVER_POINTS disks:NSPP_MAX_DISKS path:NSPP_MAX_PATH
wsites:NSPP_MAX_WINDOW_SITES attach:NSPP_MAX_ATTACH capinfo:NSPP_CAPACITY_INFO"

# config NM ARCHIVE: the symbol on the first line, then "MACRO VALUE" lines ("auto": the
# derived default of config.h).
config() {
    local nm=$1 ar=$2 syms sym rest f key val macro kv
    [ -f "$ar" ] || die "$ar: no such archive (build it first)"
    syms=$("$nm" "$ar" 2>/dev/null | awk '$2 ~ /^[WVTDRB]$/ && $3 ~ /^nspp_config_/ {print $3}' | sort -u)
    [ -n "$syms" ] || die "$ar: no nspp_config_* symbol: not built from this source tree's headers"
    [ "$(wc -l <<<"$syms")" -eq 1 ] ||
        die "$ar: objects built with different configurations (make clean, then build again):
$syms"
    sym=$syms
    echo "$sym"
    rest=${sym#nspp_config_}
    for kv in $FIELDS; do
        key=${kv%%:*}; macro=${kv#*:}
        f=${rest%%_*}; rest=${rest#"$f"}; rest=${rest#_}
        val=${f#"$key"}
        [ "$key$val" = "$f" ] && [[ "$val" =~ ^([0-9]+|auto)$ ]] ||
            die "$ar: $sym: field '$f' is not $key<value> (config.h and tools/nspp_install.sh disagree)"
        echo "$macro $val"
    done
    [ -z "$rest" ] || die "$ar: $sym: unknown fields '$rest' (add them to tools/nspp_install.sh)"
}

# The installed config.h: config.h with, right after the user-config include, every value
# of the archive's configuration fixed. An override that differs stops the compile with an
# #error that names the macro.
baked_config_h() {   # SRC_CONFIG_H SYMBOL NAME < "MACRO VALUE" lines
    local src=$1 sym=$2 name=$3 block macro val derived
    block="
/* Baked in by \`make install\` ($name): the configuration this installed archive was built
 * with, read from its configuration symbol
 * $sym.
 * A caller's override that differs stops here, naming the macro: rebuild and reinstall the
 * library with the value instead (docs/integrating.md#choosing-capacities). */
#define NSPP_INSTALLED_CONFIG 1"
    while read -r macro val; do
        if [ "$val" = auto ]; then
            case $macro in
                NSPP_MAX_DISKS) derived="NSPP_MAX_ROBOTS + NSPP_MAX_MOVERS" ;;
                NSPP_MAX_WINDOW_SITES) derived="NSPP_MAX_SITES" ;;
                *) die "$macro: no derived default known for 'auto'" ;;
            esac
            block+="
#if defined($macro)
#error \"$macro: the installed $name was built with $macro at its default ($derived); do not override it, or rebuild and reinstall the library with your value\"
#endif"
        else
            block+="
#if defined($macro) && ($macro) != $val
#error \"$macro: the installed $name was built with $macro $val; do not override it, or rebuild and reinstall the library with your value\"
#endif
#ifndef $macro
#define $macro $val
#endif"
        fi
    done
    awk -v block="$block" '
        { print }
        /^#include NSPP_USER_CONFIG/ { armed = 1; next }
        armed && /^#endif/ { print block; armed = 0; done = 1 }
        END { if (!done) exit 1 }' "$src" || die "$src: no '#include NSPP_USER_CONFIG' block to bake the configuration after"
}

root=${DESTDIR:-}${PREFIX:?PREFIX is not set}
manifest_dir=$root/share/nspp

# mkdir -p that records, in the global array made_dirs, each directory it creates
# (paths without DESTDIR), parents first.
made_dirs=()
mkdirs() {
    local d=$1 missing=()
    [ -z "${DESTDIR:-}" ] || mkdir -p "$DESTDIR"   # the staging root is the caller's
    while [ "$d" != / ] && [ "$d" != . ] && [ ! -d "${DESTDIR:-}$d" ]; do
        missing=("$d" "${missing[@]}"); d=$(dirname "$d")
    done
    for d in "${missing[@]}"; do
        mkdir "${DESTDIR:-}$d" && made_dirs+=("$d")
    done
}

files=()
put() {   # MODE SRC DEST_DIR [DEST_NAME]   (DEST_DIR without DESTDIR)
    local mode=$1 src=$2 dir=$3 name=${4:-$(basename "$2")}
    mkdirs "$dir"
    install -m "$mode" "$src" "${DESTDIR:-}$dir/$name"
    files+=("$dir/$name")
}

cmd=${1:-}; shift || true
case $cmd in
config)
    config "$1" "$2"
    ;;
install)
    name=$1 ar=$2 nm=$3 extra=$4 version=$5; shift 5
    cfg=$(config "$nm" "$ar")
    sym=$(head -n1 <<<"$cfg")
    vals=$(tail -n +2 <<<"$cfg")
    defs=$(awk '$2 != "auto" {printf "%s-D%s=%s", sep, $1, $2; sep = " "}' <<<"$vals")
    cmake_defs=$(awk '$2 != "auto" {printf "%s%s=%s", sep, $1, $2; sep = ";"}' <<<"$vals")
    if [ "$name" = nspp ]; then incsub=include; else incsub=include/$name; fi
    tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
    # A previous install of the same package: keep the directories it recorded as its own.
    old=$manifest_dir/$name.manifest
    if [ -f "$old" ]; then
        while read -r kind path; do [ "$kind" = dir ] && made_dirs+=("$path"); done <"$old"
    fi

    put 644 "$ar" "$PREFIX/lib" "lib$name.a"
    for h in include/nspp/*.h; do
        [ "$(basename "$h")" = config.h ] && continue
        put 644 "$h" "$PREFIX/$incsub/nspp"
    done
    baked_config_h include/nspp/config.h "$sym" "$name" <<<"$vals" >"$tmp/config.h"
    put 644 "$tmp/config.h" "$PREFIX/$incsub/nspp"

    cat >"$tmp/$name.pc" <<EOF
prefix=$PREFIX
libdir=\${prefix}/lib
includedir=\${prefix}/$incsub

Name: $name
Description: NSPP navigation with path priority for many differential-drive robots (static, no heap)
Version: $version
Cflags: -I\${includedir} ${extra:+$extra }$defs
Libs: -L\${libdir} -l$name ${extra:+$extra }-lm
EOF
    put 644 "$tmp/$name.pc" "$PREFIX/lib/pkgconfig"

    if [ -n "$extra" ]; then
        # One string with ; between the flags: CMake's list.
        cmake_opts="
    INTERFACE_COMPILE_OPTIONS \"${extra// /;}\"
    INTERFACE_LINK_OPTIONS \"${extra// /;}\""
        ptr=4
    else
        cmake_opts=""
        ptr=$(getconf LONG_BIT 2>/dev/null || echo 64); ptr=$((ptr / 8))
    fi
    cat >"$tmp/${name}Config.cmake" <<EOF
# $name CMake package, written by \`make install\` (docs/integrating.md).
#   find_package($name REQUIRED)
#   target_link_libraries(app PRIVATE $name::nspp)
# The target carries the include directory, the configuration's definitions (the same
# values as the installed nspp/config.h) and libm.
cmake_minimum_required(VERSION 3.13)
get_filename_component(_nspp_prefix "\${CMAKE_CURRENT_LIST_DIR}/../../.." ABSOLUTE)
if(NOT TARGET $name::nspp)
  add_library($name::nspp STATIC IMPORTED)
  set_target_properties($name::nspp PROPERTIES
    IMPORTED_LOCATION "\${_nspp_prefix}/lib/lib$name.a"
    IMPORTED_LINK_INTERFACE_LANGUAGES "C"
    INTERFACE_INCLUDE_DIRECTORIES "\${_nspp_prefix}/$incsub"
    INTERFACE_COMPILE_DEFINITIONS "$cmake_defs"
    INTERFACE_LINK_LIBRARIES "m"$cmake_opts)
endif()
set(${name}_CONFIG_SYMBOL "$sym")
unset(_nspp_prefix)
EOF
    cat >"$tmp/${name}ConfigVersion.cmake" <<EOF
# $name $version: compatible with requests for the same major version, not newer.
set(PACKAGE_VERSION "$version")
if(PACKAGE_FIND_VERSION VERSION_GREATER PACKAGE_VERSION)
  set(PACKAGE_VERSION_COMPATIBLE FALSE)
else()
  string(REGEX MATCH "^[0-9]+" _nspp_major "\${PACKAGE_VERSION}")
  if(PACKAGE_FIND_VERSION_MAJOR STREQUAL _nspp_major OR NOT PACKAGE_FIND_VERSION)
    set(PACKAGE_VERSION_COMPATIBLE TRUE)
  else()
    set(PACKAGE_VERSION_COMPATIBLE FALSE)
  endif()
  if(PACKAGE_FIND_VERSION STREQUAL PACKAGE_VERSION)
    set(PACKAGE_VERSION_EXACT TRUE)
  endif()
  unset(_nspp_major)
endif()
# Built for $((ptr * 8))-bit pointers: unsuitable for a project of another width.
if(CMAKE_SIZEOF_VOID_P AND NOT CMAKE_SIZEOF_VOID_P EQUAL $ptr)
  set(PACKAGE_VERSION "\${PACKAGE_VERSION} ($((ptr * 8))-bit)")
  set(PACKAGE_VERSION_UNSUITABLE TRUE)
endif()
EOF
    put 644 "$tmp/${name}Config.cmake" "$PREFIX/lib/cmake/$name"
    put 644 "$tmp/${name}ConfigVersion.cmake" "$PREFIX/lib/cmake/$name"

    for b in "$@"; do put 755 "$b" "$PREFIX/bin"; done

    mkdirs "$PREFIX/share/nspp"
    {
        printf 'dir %s\n' "${made_dirs[@]}" | awk '!seen[$0]++ && $2 != ""'
        printf 'file %s\n' "${files[@]}"
        echo "file $PREFIX/share/nspp/$name.manifest"
    } >"$tmp/manifest"
    install -m 644 "$tmp/manifest" "$manifest_dir/$name.manifest"
    echo "installed $name ($sym) under ${DESTDIR:-}$PREFIX: ${#files[@]} files, manifest share/nspp/$name.manifest"
    ;;
uninstall)
    shopt -s nullglob
    manifests=("$manifest_dir"/*.manifest)
    [ ${#manifests[@]} -gt 0 ] || { echo "uninstall: nothing installed under ${DESTDIR:-}$PREFIX"; exit 0; }
    dirs=()
    for m in "${manifests[@]}"; do
        n=0
        while read -r kind path; do
            case $kind in
            file) rm -f "${DESTDIR:-}$path"; n=$((n + 1)) ;;
            dir) dirs+=("$path") ;;
            esac
        done <"$m"
        echo "uninstall: $(basename "$m" .manifest): $n files removed"
    done
    # Deepest first; a directory that still holds something else stays.
    printf '%s\n' "${dirs[@]:-}" | awk 'NF' | sort -u | awk '{print length($0), $0}' | sort -rn | cut -d' ' -f2- |
        while read -r d; do rmdir "${DESTDIR:-}$d" 2>/dev/null || true; done
    ;;
*)
    die "usage: $0 install NAME ARCHIVE NM EXTRA_CFLAGS VERSION [BIN...] | uninstall | config NM ARCHIVE"
    ;;
esac
