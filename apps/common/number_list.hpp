#pragma once
// The tools' number lists: the one parser lives in lib/io (tsp-ingest's
// settings are checked in lib/vision and need it there).

#include "io/number_list.hpp"

namespace tsp::cli {

using tsp::number_list;

}  // namespace tsp::cli
