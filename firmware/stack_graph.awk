# Worst-case stack of entry points from GCC's -fcallgraph-info=su files (*.ci).
#   awk -f firmware/stack_graph.awk -v entries="nspp_a nspp_b" -v indirect=FILE build/fw/src/*.ci
# Each node carries its own frame ("56 bytes (static)"); a call costs nothing more on
# Thumb-2 (the callee's frame includes the pushed registers and LR). The worst case of
# a function is its frame plus the worst of its callees. Output, one line per entry:
#   <entry> <bytes> <flags> <deepest path>
# flags: "-" bounded and complete; otherwise a comma list of
#   rec      recursion (the figure is one trip round the cycle, not a bound)
#   dyn      a frame of dynamic size (alloca/VLA)
#   ind      an indirect call not resolved by the `indirect` file
#   ext:a    calls into code outside the archive (libm, libc, libgcc): not counted
#   cb       a call through a pointer the application supplies (listed as "-"): not counted
# The `indirect` file resolves function-pointer calls by hand: lines "caller callee...",
# names as GCC titles them (global: the name; static: "src/file.c:name"). An entry that
# resolves nothing (its caller has no indirect call, or a callee is not in the graph) is
# reported on stderr as stale.
function resolve(file, name,    k) {
    k = file SUBSEP name
    if (k in self) return k
    if ((name in gdef) && gdef[name] != "") return gdef[name]
    if (name in tkey) return tkey[name]   # a "src/x.c:static_fn" title
    return ""
}
function addflag(set, f) {
    if (f == "" ) return set
    if (index("," set ",", "," f ",") > 0) return set
    return set == "" ? f : set "," f
}
function walk(k,    i, t, tk, w, best, bp, fl, n, j, parts) {
    if (k in memo) return memo[k]
    if (k in onstack) { cyc[k] = 1; return 0 }
    onstack[k] = 1
    best = 0; bp = ""; fl = (k in dynf) ? "dyn" : ""
    for (i = 1; i <= nadj[k]; i++) {
        t = adj[k, i]
        if (t == "__indirect_call") {
            if (ttl[k] in ind) {
                n = split(ind[ttl[k]], parts, " ")
                for (j = 1; j <= n; j++) {
                    if (parts[j] == "-") { fl = addflag(fl, "cb"); continue }
                    tk = resolve(kfile[k], parts[j])
                    if (tk == "") { fl = addflag(fl, "ext:" parts[j]); continue }
                    w = walk(tk)
                    if (w > best) { best = w; bp = pathof[tk] }
                    fl = mergeflags(fl, flags[tk])
                }
            } else fl = addflag(fl, "ind")
            continue
        }
        tk = resolve(kfile[k], t)
        if (tk == "") { fl = addflag(fl, "ext:" t); continue }
        if (tk in onstack) { fl = addflag(fl, "rec"); continue }
        w = walk(tk)
        if (w > best) { best = w; bp = pathof[tk] }
        fl = mergeflags(fl, flags[tk])
    }
    delete onstack[k]
    memo[k] = self[k] + best
    pathof[k] = label[k] (bp == "" ? "" : " > " bp)
    flags[k] = fl
    return memo[k]
}
function mergeflags(a, b,    n, i, p) {
    n = split(b, p, ",")
    for (i = 1; i <= n; i++) a = addflag(a, p[i])
    return a
}
BEGIN {
    if (indirect != "") {
        while ((getline line < indirect) > 0) {
            if (line ~ /^[ \t]*#/ || line ~ /^[ \t]*$/) continue
            n = split(line, ww, " ")
            s = ""
            for (i = 2; i <= n; i++) s = s (s == "" ? "" : " ") ww[i]
            ind[ww[1]] = s
            indline[ww[1]] = line
        }
    }
}
/^node: / {
    if (!match($0, /title: "[^"]*"/)) next
    title = substr($0, RSTART + 8, RLENGTH - 9)
    if (!match($0, /[0-9]+ bytes \([a-z,]+\)/)) next   # declared only: external
    spec = substr($0, RSTART, RLENGTH)
    split(spec, sp, " ")
    k = FILENAME SUBSEP title
    self[k] = sp[1] + 0
    if (spec ~ /dynamic\)/) dynf[k] = 1
    name = title; sub(/^.*:/, "", name)
    label[k] = name; kfile[k] = FILENAME; ttl[k] = title; tkey[title] = k
    # Global names: the title has no "file:" prefix. Static ones are file-local.
    if (title !~ /:/) gdef[title] = k
    next
}
/^edge: / {
    match($0, /sourcename: "[^"]*"/); s = substr($0, RSTART + 13, RLENGTH - 14)
    match($0, /targetname: "[^"]*"/); t = substr($0, RSTART + 13, RLENGTH - 14)
    k = FILENAME SUBSEP s
    # Skip duplicate edges (one per call site).
    if ((k, t) in seen) next
    seen[k, t] = 1
    adj[k, ++nadj[k]] = t
}
END {
    for (c in ind) {
        why = ""
        if (!(c in tkey)) why = "no function of that name"
        else {
            k = tkey[c]; has = 0
            for (i = 1; i <= nadj[k]; i++) if (adj[k, i] == "__indirect_call") has = 1
            if (!has) why = "it makes no indirect call"
            n = split(ind[c], parts, " ")
            for (j = 1; j <= n && why == ""; j++)
                if (parts[j] != "-" && resolve(kfile[k], parts[j]) == "") why = "no function " parts[j]
        }
        if (why != "") printf "%s: stale entry \"%s\": %s\n", indirect, indline[c], why > "/dev/stderr"
    }
    n = split(entries, e, " ")
    for (i = 1; i <= n; i++) {
        if (!(e[i] in gdef)) { printf "%s ? missing -\n", e[i]; continue }
        k = gdef[e[i]]
        w = walk(k)
        printf "%s %d %s %s\n", e[i], w, (flags[k] == "" ? "-" : flags[k]), pathof[k]
    }
}
