#!/usr/bin/env bash
# RAM of the caller-owned workspaces at a configuration, and what one more unit of each
# capacity costs there (docs/integrating.md#choosing-capacities).
#   tools/nspp_ram.sh [CC [FLAGS...]]
#   tools/nspp_ram.sh arm-none-eabi-gcc -mcpu=cortex-m4 -mthumb -mfloat-abi=hard \
#       -mfpu=fpv4-sp-d16 -Ifirmware -DNSPP_USER_CONFIG='"nspp_fw_config.h"'
# Compiles (never links or runs) one file per configuration with CC and reads the sizes
# from the object's symbols, so it works for a cross compiler. FLAGS are the configuration.
set -euo pipefail
CC=${1:-cc}; shift || true
base=("$@")
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
types="nspp_agent nspp_fleet nspp_planner nspp_voronoi nspp_grid nspp_graph nspp_path"
# The planner's members (nspp_planner, planner.h), under the same conditions as there.
members='grid vd graph sites route route2 nav scratch
 #NSPP_MAX_WINDOW_SITES>0 wsites
 #NSPP_ROADMAP_MAX_NODES>0 rm_goal site_order site_bucket exit_cost exit_rm
 #NSPP_ROADMAP_MAX_NODES>0&&NSPP_ROADMAP_BUILD rm_store'
{
    echo '#include <nspp/nspp.h>'
    for t in $types; do echo "const char sz_$t[sizeof($t)] = {0};"; done
    for m in $members; do
        case $m in
        \#*) cond=${m#\#}; echo "#if $cond" ;;
        *) echo "const char mb_$m[sizeof(((nspp_planner *)0)->$m)] = {0};" ;;
        esac
        case $m in rm_store|wsites|exit_rm) echo '#endif' ;; esac
    done
} >"$tmp/s.c"
NM=nm; case $CC in *-gcc) NM=${CC%gcc}nm ;; esac
sizes() {   # FLAGS... -> "type bytes" lines
    "$CC" -std=c11 -Iinclude "$@" -c "$tmp/s.c" -o "$tmp/s.o"
    "$NM" -S "$tmp/s.o" | while read -r _ size _ name; do
        case $name in sz_*) echo "${name#sz_} $((16#$size))" ;; mb_*) echo "${name} $((16#$size))" ;; esac
    done
}
value() {   # MACRO FLAGS... -> the macro's value at that configuration
    local m=$1; shift
    printf '#include <nspp/config.h>\nNSPP_VALUE_OF %s\n' "$m" >"$tmp/v.c"
    "$CC" -std=c11 -Iinclude "$@" -E -P "$tmp/v.c" | awk '$1 == "NSPP_VALUE_OF" {$1 = ""; print substr($0, 2)}'
}
declare -A at0
while read -r t b; do at0[$t]=$b; done < <(sizes "${base[@]}")
echo "sizeof at this configuration ($CC ${base[*]:-}), bytes:"
for t in $types; do printf '  %-14s %9d\n' "$t" "${at0[$t]}"; done
echo "nspp_planner by member (the rest: def, counts, stats, the roadmap view):"
rest=${at0[nspp_planner]}
for m in $members; do
    case $m in \#*) continue ;; esac
    [ -n "${at0[mb_$m]:-}" ] || continue
    printf '  %-14s %9d\n' "$m" "${at0[mb_$m]}"
    rest=$((rest - at0[mb_$m]))
done
printf '  %-14s %9d\n' "(rest)" "$rest"
echo "each capacity raised by a step: bytes more (an agent holds its planner and peer table, the fleet one agent per robot, the planner its Voronoi workspace, grid and graph):"
printf '  %-24s %6s %5s  %10s %10s %12s %12s %9s\n' capacity value step nspp_agent nspp_fleet nspp_planner nspp_voronoi nspp_grid
for ms in NSPP_MAX_SITES:32 NSPP_GRID_MAX_CELLS:1024 NSPP_MAX_ROBOTS:1 NSPP_MAX_PATH:8 \
          NSPP_MAX_MOVERS:1 NSPP_MAX_OBSTACLES:1; do
    m=${ms%:*} step=${ms#*:}
    v=$(value "$m" "${base[@]}")
    # The capacity is given last: a -D after the user config's #define would not win, so
    # the new value goes through a user config of its own that includes the base one.
    user=$(printf '%s\n' "${base[@]}" | sed -n 's/^-DNSPP_USER_CONFIG=//p')
    {
        [ -n "$user" ] && echo "#include $user"
        echo "#undef $m"
        echo "#define $m $((v + step))"
    } >"$tmp/bump.h"
    flags=()
    for f in "${base[@]}"; do case $f in -DNSPP_USER_CONFIG=*|-D"$m"=*) ;; *) flags+=("$f") ;; esac; done
    declare -A at1=()
    while read -r t b; do at1[$t]=$b; done < <(sizes "${flags[@]}" -I"$tmp" -DNSPP_USER_CONFIG='"bump.h"')
    printf '  %-24s %6s %5s  %10d %10d %12d %12d %9d\n' "$m" "$v" "+$step" \
        $((at1[nspp_agent] - at0[nspp_agent])) $((at1[nspp_fleet] - at0[nspp_fleet])) $((at1[nspp_planner] - at0[nspp_planner])) \
        $((at1[nspp_voronoi] - at0[nspp_voronoi])) $((at1[nspp_grid] - at0[nspp_grid]))
    unset at1
done
