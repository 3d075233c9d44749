#include <nspp/livelock.h>

#if NSPP_AGENT_LIVELOCK

nspp_livelock_def nspp_livelock_def_default(void)
{
    nspp_livelock_def d;
    d.after_s = 12.0f;
    d.min_yields = 2;
    d.max_level = 3;
    return d;
}

bool nspp_livelock_def_valid(const nspp_livelock_def *d)
{
    NSPP_ASSERT(d != NULL);
    return d->after_s > 0.0f && d->after_s < 1e30f && d->min_yields >= 1 && d->max_level >= 0 && d->max_level <= 8;
}

void nspp_livelock_reset(nspp_livelock *l)
{
    NSPP_ASSERT(l != NULL);
    l->stuck_s = 0.0f;
    l->yields = 0;
    l->level = 0;
}

void nspp_livelock_tick(nspp_livelock *l, const nspp_livelock_def *d, bool progressed, float dt_s)
{
    NSPP_ASSERT(l != NULL && d != NULL);
    if (progressed) {
        nspp_livelock_reset(l);
        return;
    }
    l->stuck_s += dt_s;
    /* Yields that keep coming back to the same place: give way longer (docs/paper.md#waiting-chains). */
    if (l->stuck_s >= d->after_s && l->yields >= d->min_yields) {
        if (l->level < d->max_level)
            l->level++;
        l->events++;
        l->stuck_s = 0.0f;
        l->yields = 0;
    }
}

float nspp_livelock_yield_scale(nspp_livelock *l)
{
    NSPP_ASSERT(l != NULL);
    l->yields++;
    return (float)(1 << l->level);
}

#endif /* NSPP_AGENT_LIVELOCK */
