#include "filter/model_bank.hpp"

namespace tsp {

template class Tracker<double, CvModel<double>>;
template class Tracker<double, CtrvModel<double>>;
template class Tracker<double, ImmModel<double>>;

}  // namespace tsp
