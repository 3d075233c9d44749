/* The real-floor firmware image (build/fwimg/nspp_fw_real.elf): the firmware capacities of
 * nspp_fw_config.h with every real-floor switch back on, for a Cortex-M4F part with 64 KiB
 * of flash or more (docs/firmware.md#real-floor-image). The paper image
 * (nspp_fw_config.h alone) has to leave them out to fit 32 KiB. Used with
 * -DNSPP_USER_CONFIG='"nspp_fw_real_config.h"'; it overrides only the switches. */
#ifndef NSPP_FW_REAL_CONFIG_H
#define NSPP_FW_REAL_CONFIG_H

#include "nspp_fw_config.h"

/* The fault model (docs/faults.md): message age, lost peers, latency, hysteresis, guard. */
#undef NSPP_AGENT_FAULT_MODEL
#define NSPP_AGENT_FAULT_MODEL 1
/* Disks sized by the blended estimate's error bound (docs/faults.md#estimate-bound). */
#undef NSPP_AGENT_EST_BOUND
#define NSPP_AGENT_EST_BOUND 1
/* Mover lanes: no sector wait in a mover's sweep, no step into one it may stop in
 * (docs/faults.md#mover-lanes). */
#undef NSPP_AGENT_MOVER_LANE
#define NSPP_AGENT_MOVER_LANE 1
/* The guard keeps clear of where a peer's broadcast motion takes it this tick
 * (docs/agent.md#guard-peer-motion). */
#undef NSPP_AGENT_GUARD_MOTION
#define NSPP_AGENT_GUARD_MOTION 1
/* Mover escape in any direction, turning first (docs/faults.md#mover-escape). */
#undef NSPP_AGENT_MOVER_TURN
#define NSPP_AGENT_MOVER_TURN 1
/* Route hysteresis widened by the estimate's bound (docs/paper.md#noise-hysteresis). */
#undef NSPP_AGENT_NOISE_HYSTERESIS
#define NSPP_AGENT_NOISE_HYSTERESIS 1
/* Steering while driving (control.h). */
#undef NSPP_CONTROL_STEER
#define NSPP_CONTROL_STEER 1
/* Speed scaling and moving priority (docs/paper.md#speed-scaling, #moving-priority). */
#undef NSPP_AGENT_SPEED_SCALING
#define NSPP_AGENT_SPEED_SCALING 1
/* Predicted peer motion (docs/paper.md#yield-guard-motion, #peer-lookahead). */
#undef NSPP_AGENT_HORIZON
#define NSPP_AGENT_HORIZON 1
/* Following a higher peer (docs/paper.md#follow-higher). */
#undef NSPP_AGENT_FOLLOW
#define NSPP_AGENT_FOLLOW 1
/* Time in state (nspp_agent.state_s). */
#undef NSPP_AGENT_TIME_IN_STATE
#define NSPP_AGENT_TIME_IN_STATE 1
/* Live-lock detection (longer yields after repeated ones without progress). */
#undef NSPP_AGENT_LIVELOCK
#define NSPP_AGENT_LIVELOCK 1
/* Narrow gaps in the GVD (docs/paper.md#narrow-gaps; off unless nspp_planner_def.narrow_gaps). */
#undef NSPP_GVD_NARROW_GAPS
#define NSPP_GVD_NARROW_GAPS 1

/* Parked robots give way (docs/agent.md#parked-robots). */
#undef NSPP_AGENT_PARK_ASIDE
#define NSPP_AGENT_PARK_ASIDE 1

/* The route yield (docs/paper.md#route-yield). */
#undef NSPP_AGENT_ROUTE_YIELD
#define NSPP_AGENT_ROUTE_YIELD 1

/* Views bounded by relevance (docs/scale.md; they act once a window is compiled in). */
#undef NSPP_AGENT_RELEVANT_VIEW
#define NSPP_AGENT_RELEVANT_VIEW 1

#endif
