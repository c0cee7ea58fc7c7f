// The lab's one switch between the paper's filter and the consistent model (issue 10):
//   paper:      process_model constant (Q = q E), every update learns (observable_update
//               off), P0 = p0_range^2 E on T too (bounded_prior off), dT constant (walk 0);
//   consistent: Q from the gyro error model, no learning along unresolved directions,
//               the bounded prior, and a dT random walk.
// Anything else (the switch's four settings set otherwise) is "mixed". The propagation form,
// q, R, the gyro model's sizes and the rest are left as they are.
#pragma once

#include "magcone/settings.hpp"

namespace magcone::lab {

enum class FilterModel { kPaper, kConsistent, kMixed };

FilterModel filter_model(const MagFilterSettings& f);
// kMixed changes nothing. kConsistent keeps a non-zero dT walk the user chose, else takes
// the default one.
void set_filter_model(MagFilterSettings& f, FilterModel model);

}  // namespace magcone::lab
