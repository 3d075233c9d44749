/// @file shortcut.h
/// Route shortening, paper Algorithm 1 (§3.2; the shortcut step of docs/planner.md): from `scan` (starting
/// at the route's first point), take the farthest later point `check` (searched from
/// the target backwards) whose connecting segment is free, jump there, repeat until
/// the target is reached.
#ifndef NSPP_SHORTCUT_H
#define NSPP_SHORTCUT_H

#include <nspp/types.h>
#include <nspp/graph.h>

/// Segment predicate: true when the segment a -> b is free for the robot. `ctx` is the
/// caller's. It is always called with `a` earlier on the route than `b`.
typedef bool (*nspp_shortcut_free_fn)(void *ctx, nspp_point a, nspp_point b);

/// Shorten the route pts[idx[0]], ..., pts[idx[n-1]] (`idx` NULL: pts[0 .. n-1]) with
/// Algorithm 1 and write the kept points, first and last included, to out[0 .. *n_out).
///
/// Reading of the pseudo-code: after a jump, `scan` becomes `check` (the text: "the
/// scan number will be changed to the number of check"), not check + 1. If no later
/// point is visible from `scan` (a predicate stricter than the one that built the
/// route), the route's own next point is kept, so the output never skips a point
/// without a free segment having been found; that next point is therefore never tested
/// (its answer would not change the choice). At most (n-1)(n-2)/2 predicate calls,
/// typically O(n) when long shortcuts exist.
/// Returns NSPP_OK, NSPP_ERR_INVALID (n < 1), NSPP_ERR_CAPACITY (more than max_out
/// points; *n_out = 0).
nspp_status nspp_shortcut_path(const nspp_point *pts, const nspp_graph_index *idx, int n, nspp_shortcut_free_fn seg_free,
                               void *ctx, nspp_point *out, int max_out, int *n_out);

/// Waypoint tightening after Algorithm 1 (not in the paper; nspp_planner uses it unless
/// paper_strict). Algorithm 1 can only keep Voronoi vertices, which sit midway between
/// obstacles, so its path bends far from the corners it goes around. Each sweep, for
/// every interior point p[i] with neighbours a = p[i-1], b = p[i+1]:
/// - drop it when a -> b is free;
/// - pull it towards its projection on segment ab (bisection, `steps` halvings) while
///   a -> q and q -> b stay free;
/// - cut the corner: replace it by q1 on [p, a] and q2 on [p, b] at the same fraction
///   (bisection on q1 -> q2) when that is free, so a bend can wrap two obstacle corners.
/// Integer points; a move is taken only when it shortens the path (so the length never
/// grows, the ends never move, and every segment is one the predicate accepted or was in
/// the input). At most `passes` sweeps; *n stays <= max. O(passes * n * steps) predicate
/// calls. Edits pts[0 .. *n) in place.
void nspp_shortcut_tighten(nspp_point *pts, int *n, int max, nspp_shortcut_free_fn seg_free, void *ctx, int passes,
                       int steps);

#endif /* NSPP_SHORTCUT_H */
