/// @file avoid.h
/// Sector avoidance (paper §3.4, Eq. 6): robot j stops while a robot n of *lower* path
/// priority (n > j) is inside j's sector, D_jn < R_j = h * L_j and |G_jn| < Theta_j.
/// Robots of higher priority never stop j: j does not plan around lower robots, and the
/// lower robots plan around j.
///
/// Geometry: D_jn is the centre distance, px. G_jn is the angle robot j would rotate to
/// face robot n's centre (atan2 of the offset minus j's heading, wrapped to (-pi, pi]).
/// Theta_j is therefore a *half*-angle: the sector spans 2 * Theta_j around the heading
/// (90 degrees in total at the paper's Theta = 45 degrees). Both comparisons are strict,
/// as in Eq. 6: a robot exactly on the rim or the side edge is outside.
///
/// docs/paper.md#side-corridor: the sector misses robots approached from the side (45-90 degrees off
/// the heading). By default j also stops for a lower robot inside its forward corridor:
/// lateral offset |d_perp| < L_j + L_n + corridor_margin_px and 0 <= d_along <= R_j.
/// `paper_strict` drops the corridor.
#ifndef NSPP_AVOID_H
#define NSPP_AVOID_H

#include <nspp/types.h>

/// Tunables of sector avoidance; fill with nspp_avoid_def_default().
typedef struct nspp_avoid_def {
    float sector_h;           ///< h in R_j = h * L_j (paper: >= 4; simulation 4.5)
    float sector_deg;         ///< Theta_j, half-angle of the sector, degrees (paper: >= 30; simulation 45)
    float corridor_margin_px; ///< extra lateral clearance of the corridor test, px (default 4)
    bool paper_strict;        ///< true: sector only (Eq. 6 literally), no corridor
} nspp_avoid_def;

/// Paper values: h = 4.5, Theta = 45 degrees, corridor margin 4 px, paper_strict false.
nspp_avoid_def nspp_avoid_def_default(void);

/// Check a def against the paper's bounds: h >= 4, 30 <= Theta < 180 degrees, margin >= 0,
/// all finite. Returns NSPP_OK or NSPP_ERR_INVALID. def non-NULL. O(1).
nspp_status nspp_avoid_def_validate(const nspp_avoid_def *def);

/// A robot as the avoidance test sees it.
typedef struct nspp_avoid_agent {
    nspp_vec pos;       ///< centre, px
    float heading_rad;  ///< moving direction (same frame as control.h)
    float radius_px;    ///< L, px (> 0)
    int priority;       ///< 1 = highest
} nspp_avoid_agent;

/// Why a robot must stop.
typedef enum nspp_avoid_reason {
    NSPP_AVOID_NONE = 0,     ///< free to move
    NSPP_AVOID_SECTOR = 1,   ///< Eq. 6: a lower robot in the sector
    NSPP_AVOID_CORRIDOR = 2  ///< a lower robot in the forward corridor, not in the sector (docs/paper.md#side-corridor)
} nspp_avoid_reason;

/// Classify where `other` lies for `self`, ignoring priorities: NSPP_AVOID_SECTOR if
/// Eq. 6 holds, else NSPP_AVOID_CORRIDOR if the corridor test holds (and not strict),
/// else NSPP_AVOID_NONE. O(1).
nspp_avoid_reason nspp_avoid_classify(const nspp_avoid_def *def, const nspp_avoid_agent *self,
                                      const nspp_avoid_agent *other);

/// True when robot `self` must stop this tick: some agent in others[0 .. n-1] with a
/// larger priority number (lower priority) than self's lies in its sector or corridor.
/// The nearest such agent (centre distance, ties to the lowest index) is reported in
/// *cause (index into others, -1 when free) and its reason in *why; either may be NULL.
/// Agents with the same priority as self (self itself, if passed) are ignored.
/// def, self non-NULL, others non-NULL when n > 0. O(n).
bool nspp_avoid_must_stop(const nspp_avoid_def *def, const nspp_avoid_agent *self, const nspp_avoid_agent *others,
                          int n, int *cause, nspp_avoid_reason *why);

#endif /* NSPP_AVOID_H */
