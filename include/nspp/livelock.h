/// @file livelock.h
/// Live-lock detection for one robot (docs/paper.md#waiting-chains): robots that keep
/// yielding to each other without getting closer to their goals. The waiting-chain rule
/// makes a stalled robot yield for yield_s; when the yields repeat and the robot still
/// makes no progress, the next yields last longer (doubling, capped), so one side of the
/// deadlock gives way long enough for the other to pass. Plain data, no globals; the
/// agent calls it from its chain step.
#ifndef NSPP_LIVELOCK_H
#define NSPP_LIVELOCK_H

#include <nspp/types.h>

/// Tunables; get them from nspp_livelock_def_default().
typedef struct nspp_livelock_def {
    float after_s;  ///< no progress this long, with min_yields yields started in it: a live-lock (default 12 s)
    int min_yields; ///< yields that make a stall a live-lock (>= 1; default 2)
    int max_level;  ///< a live-lock doubles the yields that follow, up to 2^max_level (0 ... 8; default 3: 8x)
} nspp_livelock_def;

/// State of one robot's detector: zero it (or nspp_livelock_reset) at each new leg.
typedef struct nspp_livelock {
    float stuck_s; ///< time since the last progress (or since the last live-lock), s
    int yields;    ///< yields started in that time
    int level;     ///< the next yield lasts 2^level times yield_s; back to 0 on progress
    int events;    ///< live-locks detected (each raised the level; statistics)
} nspp_livelock;

#if NSPP_AGENT_LIVELOCK
/// Defaults: 12 s, 2 yields, up to 8x.
nspp_livelock_def nspp_livelock_def_default(void);

/// True when the def's values are in range.
bool nspp_livelock_def_valid(const nspp_livelock_def *d);

/// Forget the stall and the escalation (progress, a new leg); keeps `events`.
void nspp_livelock_reset(nspp_livelock *l);

/// One control tick of dt_s: `progressed` when the robot got closer to its goal (the
/// agent's progress_px rule). Without progress for after_s and with min_yields yields
/// started in that time, the level rises by one (up to max_level) and `events` counts
/// it; the window starts again. O(1).
void nspp_livelock_tick(nspp_livelock *l, const nspp_livelock_def *d, bool progressed, float dt_s);

/// A yield starts: counts it and returns its length in yield_s units, 2^level. O(1).
float nspp_livelock_yield_scale(nspp_livelock *l);
#else /* compiled out (config.h NSPP_AGENT_LIVELOCK 0): every yield lasts yield_s */
static inline nspp_livelock_def nspp_livelock_def_default(void)
{
    const nspp_livelock_def d = {12.0f, 2, 3};
    return d;
}
static inline bool nspp_livelock_def_valid(const nspp_livelock_def *d) { return d != NULL; }
static inline void nspp_livelock_reset(nspp_livelock *l) { (void)l; }
static inline void nspp_livelock_tick(nspp_livelock *l, const nspp_livelock_def *d, bool progressed, float dt_s)
{
    (void)l, (void)d, (void)progressed, (void)dt_s;
}
static inline float nspp_livelock_yield_scale(nspp_livelock *l)
{
    (void)l;
    return 1.0f;
}
#endif

#endif /* NSPP_LIVELOCK_H */
