// The `thesis` model family (see thesis_model.hpp).
#include "core/thesis_model.hpp"

#include <stdexcept>

namespace stepsynth {

Result SimulateThesis(const Scenario&) {
  throw std::invalid_argument("simulation.model = \"thesis\": the thesis model family is being implemented");
}

}  // namespace stepsynth
