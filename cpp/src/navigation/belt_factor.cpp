#include "surfctl/navigation/navigation_function.hpp"

#include <cmath>

// β_B = (δ² − (h − δ)²)/δ², the belt zone's factor of mode B (paper §III.A): zero on the
// inner boundary g1 and the outer one g2, one on g′ where the tool presses by ε_d
// (geometry/belt_zone.cpp has h(q) and β_B(h); docs/navigation.md §1).
namespace surfctl {

void NavigationFunction::beltFactor(Workspace& ws, NavigationMode mode, double h) {
  NavigationEvaluation& e = ws.eval;
  if (mode == NavigationMode::B) {
    const double bB = belt_->betaB(h);
    tmp_ = belt_->betaBDerivative(h) * grad_h_;
    e.beta_belt = bB;
    addFactor(bB, tmp_, NavigationFactor::Belt, -1);
  } else {
    e.beta_belt = 1.0;
  }
}

}  // namespace surfctl
