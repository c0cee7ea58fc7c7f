// Paper / consistent switch (filter_model.hpp).
#include "magcone/lab/filter_model.hpp"

namespace magcone::lab {

FilterModel filter_model(const MagFilterSettings& f) {
  if (f.process_model == ProcessModel::kConstant && !f.observable_update && !f.bounded_prior &&
      f.hard_iron_walk_uT_sqrt_s == 0.0)
    return FilterModel::kPaper;
  if (f.process_model == ProcessModel::kGyroErrors && f.observable_update && f.bounded_prior &&
      f.hard_iron_walk_uT_sqrt_s > 0.0)
    return FilterModel::kConsistent;
  return FilterModel::kMixed;
}

void set_filter_model(MagFilterSettings& f, FilterModel model) {
  if (model == FilterModel::kMixed) return;
  const bool paper = model == FilterModel::kPaper;
  f.process_model = paper ? ProcessModel::kConstant : ProcessModel::kGyroErrors;
  f.observable_update = !paper;
  f.bounded_prior = !paper;
  if (paper)
    f.hard_iron_walk_uT_sqrt_s = 0.0;
  else if (!(f.hard_iron_walk_uT_sqrt_s > 0.0))
    f.hard_iron_walk_uT_sqrt_s = MagFilterSettings{}.hard_iron_walk_uT_sqrt_s;
}

}  // namespace magcone::lab
