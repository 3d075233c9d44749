/// @file nspp.h
/// Umbrella header: every public header of libnspp. Include this, or only the modules
/// you use (`#include <nspp/fleet.h>` pulls in the planner, control and avoid headers).
#ifndef NSPP_NSPP_H
#define NSPP_NSPP_H

#include <nspp/config.h>
#include <nspp/types.h>
#include <nspp/geom.h>
#include <nspp/map.h>
#include <nspp/grid.h>
#include <nspp/voronoi.h>
#include <nspp/gvd.h>
#include <nspp/graph.h>
#include <nspp/shortcut.h>
#include <nspp/planner.h>
#include <nspp/control.h>
#include <nspp/avoid.h>
#include <nspp/msg.h>
#include <nspp/agent.h>
#include <nspp/fleet.h>

#endif /* NSPP_NSPP_H */
