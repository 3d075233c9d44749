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

/// Who gives way when a higher robot's sector holds a lower one (docs/paper.md#moving-priority).
typedef enum nspp_priority_mode {
    NSPP_PRIORITY_PATH = 0,   ///< the paper's path priority: the higher robot stops (§3.4)
    NSPP_PRIORITY_MOVING = 1  ///< moving priority (paper §5): the higher robot keeps going while the
                              ///< lower one can still give way; the lower one slows or detours
} nspp_priority_mode;

/// Tunables of sector avoidance; fill with nspp_avoid_def_default().
typedef struct nspp_avoid_def {
    float sector_h;           ///< h in R_j = h * L_j (paper: >= 4; simulation 4.5)
    float sector_deg;         ///< Theta_j, half-angle of the sector, degrees (paper: >= 30; simulation 45)
    float corridor_margin_px; ///< extra lateral clearance of the corridor test, px (default 4)
    bool paper_strict;        ///< true: sector only (Eq. 6 literally), no corridor, no speed scaling,
                              ///< path priority
    nspp_priority_mode priority_mode; ///< path or moving priority (default: see nspp_avoid_def_default)
    bool speed_scaling;       ///< true (default): speed scaling (docs/paper.md#speed-scaling); false:
                              ///< the sector's stop/go with path priority, whatever priority_mode says
    float predict_s;          ///< horizon of the sector's speed scaling against a lower robot, s (default 1)
    float give_way_s;         ///< horizon over which a lower robot keeps out of the higher robots'
                              ///< predicted disks, s (default 0: it does not slow for them; the
                              ///< circle sweeps are slower with it, docs/paper.md#speed-scaling)
    float contact_s;          ///< moving priority: the higher robot's horizon against a lower robot
                              ///< that gives way, s (default 0.5)
    float clear_px;           ///< speed scaling keeps surface gaps of at least this, px (default 3)
    float hold_s;             ///< moving priority: once a higher robot stops for a lower robot that
                              ///< cannot give way, it keeps stopping for it this long, s (default 0.5)
} nspp_avoid_def;

/// Paper values: h = 4.5, Theta = 45 degrees, corridor margin 4 px, paper_strict false;
/// sector speed-scaling horizon 1 s, give-way horizon 0 (off), contact horizon 0.5 s, gap
/// 3 px, hold 0.5 s; priority mode NSPP_AVOID_DEFAULT_MODE.
nspp_avoid_def nspp_avoid_def_default(void);

/// Check a def against the paper's bounds: h >= 4, 30 <= Theta < 180 degrees, margin >= 0,
/// a known priority mode, horizons 0 ... 60 s, gap and hold >= 0, all finite. Returns NSPP_OK or NSPP_ERR_INVALID. def non-NULL. O(1).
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

/// A disk moving at a constant velocity, for speed scaling.
typedef struct nspp_avoid_motion {
    nspp_vec pos;       ///< centre now, px
    nspp_vec vel;       ///< velocity, px/s
    float radius_px;    ///< > 0
} nspp_avoid_motion;

/// Fractions of the speed speed scaling chooses from: k / NSPP_AVOID_SPEED_STEPS.
#define NSPP_AVOID_SPEED_STEPS 8

/// Speed scaling (docs/paper.md#speed-scaling): the largest s in {1, 7/8, ..., 1/8} such
/// that `self` moving at s * self->vel keeps, over [0, horizon_s], a surface gap of at
/// least clear_px to every disk of others[0 .. n-1] moving at its velocity (each one's
/// *predicted disk*: radius + clear_px around its straight-line motion) — or, for a disk it
/// is already closer to than that, never gets closer than it is now; 0 when no fraction
/// does (standing is the only safe choice left to self). clear_px may be INFINITY: then only
/// motion that never closes in on any disk passes. Deterministic, O(n * NSPP_AVOID_SPEED_STEPS).
/// self non-NULL, others non-NULL when n > 0, horizon_s >= 0.
float nspp_avoid_speed_scale(const nspp_avoid_motion *self, const nspp_avoid_motion *others, int n, float horizon_s,
                             float clear_px);

/// The test nspp_avoid_speed_scale applies to one fraction s and one disk, as a margin, px:
/// the smallest surface gap over [0, horizon_s] between self at s * self->vel and `other`,
/// minus the smaller of clear_px and the gap now. s passes for this disk when the margin is
/// >= -NSPP_AVOID_CLOSE_EPS_PX; the more negative, the deeper self would get into the
/// predicted disk. self, other non-NULL. O(1).
float nspp_avoid_speed_margin(const nspp_avoid_motion *self, float s, const nspp_avoid_motion *other, float horizon_s,
                              float clear_px);

/// Closing in by less than this over the horizon counts as not closing in, px.
#define NSPP_AVOID_CLOSE_EPS_PX 1e-3f

#endif /* NSPP_AVOID_H */
