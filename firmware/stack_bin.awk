# Worst-case stack of functions of a linked image, from its disassembly: a second
# analysis beside stack_graph.awk that also covers newlib, libm and libgcc code.
#   arm-none-eabi-objdump -d --no-show-raw-insn img.elf |
#     awk -f firmware/stack_bin.awk -v entries="f g" -v indirect=firmware/stack_indirect.txt
# Frame of a function = every sp decrement in its body, summed (push/stmdb sp!, vpush,
# sub sp, #imm): conservative when a push sits on one branch only. Calls: bl/blx <f>,
# and b/b.w to another function's first instruction (tail call). Output per entry:
#   <entry> <bytes> <flags> <deepest path>
# flags as in stack_graph.awk: ind (blx register not in `indirect`), dyn (sub sp, reg),
# rec (a call cycle), cb (application pointer).
# Functions are keyed by their start address, not their name: two files' static
# functions of the same name (graph.c's and voronoi.c's heap_up) stay apart. Names in
# `indirect` and `entries` are looked up by name (global names are unique).
function regs(list,    n, i, p, a, b, c) {
    gsub(/[{} ]/, "", list)
    n = split(list, p, ",")
    c = 0
    for (i = 1; i <= n; i++) {
        if (p[i] ~ /-/) {
            split(p[i], a, "-")
            c += (substr(a[2], 2) + 0) - (substr(a[1], 2) + 0) + 1
        } else c++
    }
    return c
}
function addflag(set, f) {
    if (f == "") return set
    if (index("," set ",", "," f ",") > 0) return set
    return set == "" ? f : set "," f
}
function mergeflags(a, b,    n, i, p) {
    n = split(b, p, ",")
    for (i = 1; i <= n; i++) a = addflag(a, p[i])
    return a
}
function walk(f,    i, t, w, best, bp, fl, n, j, parts) {
    if (f in memo) return memo[f]
    if (f in onstack) return 0
    onstack[f] = 1
    best = 0; bp = ""; fl = (f in dyn) ? "dyn" : ""
    if ((f in indcall) && !(nm_of[f] in ind)) fl = addflag(fl, "ind")
    if ((f in indcall) && (nm_of[f] in ind)) {
        n = split(ind[nm_of[f]], parts, " ")
        for (j = 1; j <= n; j++) {
            if (parts[j] == "-") { fl = addflag(fl, "cb"); continue }
            if (!(parts[j] in addr_of)) continue
            t = addr_of[parts[j]]
            w = walk(t)
            if (w > best) { best = w; bp = pathof[t] }
            fl = mergeflags(fl, flags[t])
        }
    }
    for (i = 1; i <= ncall[f]; i++) {
        t = call[f, i]
        if (!(t in frame)) continue
        if (t in onstack) { fl = addflag(fl, "rec"); continue }
        w = walk(t)
        if (w > best) { best = w; bp = pathof[t] }
        fl = mergeflags(fl, flags[t])
    }
    delete onstack[f]
    memo[f] = frame[f] + best
    pathof[f] = nm_of[f] (bp == "" ? "" : " > " bp)
    flags[f] = fl
    return memo[f]
}
BEGIN {
    FS = "\t"
    if (indirect != "") {
        while ((getline line < indirect) > 0) {
            if (line ~ /^[ \t]*#/ || line ~ /^[ \t]*$/) continue
            n = split(line, ww, " ")
            s = ""
            for (i = 2; i <= n; i++) { x = ww[i]; sub(/^.*:/, "", x); s = s (s == "" ? "" : " ") x }
            k = ww[1]; sub(/^.*:/, "", k)
            ind[k] = s
        }
    }
}
/^[0-9a-f]+ <[^>]+>:$/ {
    name = $0; sub(/^[0-9a-f]+ </, "", name); sub(/>:$/, "", name)
    cur = $0; sub(/ .*/, "", cur); sub(/^0+/, "", cur)
    nm_of[cur] = name
    if (!(name in addr_of)) addr_of[name] = cur
    frame[cur] = 0
    next
}
cur != "" && NF >= 2 {
    op = $2; arg = $3
    if (op == "push" || (op ~ /^stmdb/ && arg ~ /^sp!/)) { a = arg; sub(/^sp!, */, "", a); frame[cur] += 4 * regs(a) }
    else if (op == "vpush") { c = regs(arg); frame[cur] += (arg ~ /d[0-9]/ ? 8 : 4) * c }
    else if (op ~ /^sub(w|\.w)?$/ && arg ~ /^sp, /) {
        if (match(arg, /#[0-9]+/)) frame[cur] += substr(arg, RSTART + 1, RLENGTH - 1) + 0
        else dyn[cur] = 1
    }
    else if (op ~ /^blx?$/ && match(arg, /^[0-9a-f]+ <[^>]+>/)) {
        if (arg !~ /\+0x/) { t = arg; sub(/ .*/, "", t); sub(/^0+/, "", t); call[cur, ++ncall[cur]] = t }
    }
    else if (op == "blx") indcall[cur] = 1
    else if (op ~ /^b(\.w|\.n)?$/ && match(arg, /^[0-9a-f]+ <[^>+]+>/)) {
        t = arg; sub(/ .*/, "", t); sub(/^0+/, "", t)
        if (t != cur) call[cur, ++ncall[cur]] = t   # tail call to another function
    }
}
END {
    n = split(entries, e, " ")
    for (i = 1; i <= n; i++) {
        if (!(e[i] in addr_of)) { printf "%s ? notlinked -\n", e[i]; continue }
        k = addr_of[e[i]]
        w = walk(k)
        printf "%s %d %s %s\n", e[i], w, (flags[k] == "" ? "-" : flags[k]), pathof[k]
    }
}
