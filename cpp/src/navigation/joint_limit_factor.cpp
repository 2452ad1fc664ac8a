#include "surfctl/navigation/navigation_function.hpp"

#include <cmath>

#include "navigation/squashing.hpp"

// β_b, the joint limits (paper §III.B): the product over the joints of the squashed
// normalized margins (q_max,i − q_i)(q_i − q_min,i)/ρ_i², ρ_i the half range
// (docs/navigation.md §1). One factor of β, with its own product rule.
namespace surfctl {

using navigation_detail::squash;

void NavigationFunction::jointLimitFactor(Workspace& ws, const Eigen::Ref<const Eigen::VectorXd>& q) {
  const int n = model_->dof();
  NavigationEvaluation& e = ws.eval;
  {
    // Each joint's squashed margin depends on q_i alone, so ∂β_b/∂q_i = s'_i ∏_{k≠i} s_k:
    // prefix/suffix products again, never dividing by an s_k that may be 0.
    for (int i = 0; i < n; ++i) {
      const double lo = model_->positionLower()[i], hi = model_->positionUpper()[i];
      const double rho2 = half_range_[i] * half_range_[i];
      const double b = (hi - q[i]) * (q[i] - lo) / rho2;
      const double db = (hi + lo - 2.0 * q[i]) / rho2;
      double ds = 0.0;
      jl_value_[i] = squash(b, params_.joint_limit_influence, ds);
      jl_deriv_[i] = ds * db;
    }
    jl_suffix_[n - 1] = 1.0;
    for (int i = n - 2; i >= 0; --i) jl_suffix_[i] = jl_suffix_[i + 1] * jl_value_[i + 1];
    double bb = 1.0;
    for (int i = 0; i < n; ++i) {
      tmp_[i] = jl_deriv_[i] * bb * jl_suffix_[i];
      bb *= jl_value_[i];
    }
    e.beta_joint_limits = bb;
    addFactor(bb, tmp_, NavigationFactor::JointLimits, -1);
  }
}

}  // namespace surfctl
