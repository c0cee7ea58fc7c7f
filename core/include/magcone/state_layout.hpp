// State layout of the magnetometer filter, defined once: x = [T; dT], where
//   T  = Earth's field in body axes (uT), rotating against the body rate: dT/dt = -w x T;
//   dT = the vehicle's own constant field in body axes (hard iron, uT): d(dT)/dt = 0.
// Every index into x, P, Phi or K goes through these names.
#pragma once

namespace magcone::state {

constexpr int kBlock = 3;          // each block is a 3-vector in body axes
constexpr int kEarthField = 0;     // T_body_uT starts here
constexpr int kHardIron = 3;       // hard_iron_body_uT starts here
constexpr int kSize = 6;

static_assert(kEarthField + kBlock == kHardIron, "blocks must be contiguous");
static_assert(kHardIron + kBlock == kSize, "state is exactly [T; dT]");

}  // namespace magcone::state
