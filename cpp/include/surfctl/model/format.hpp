#pragma once
// How a number is printed in a message (validation errors, scenario errors). One
// formatter for the whole library so every message reads the same: std::to_string(double)
// prints a fixed six decimals, so 1e-9 reads as "0.000000" and 0.25 as "0.250000".
#include <Eigen/Core>
#include <string>

namespace surfctl {

/// The shortest text that reads back to the same double, as Python's repr(float) writes
/// it: 0.25 -> "0.25", 1e-9 -> "1e-09", 100 -> "100.0", 1e16 -> "1e+16", NaN -> "nan",
/// infinity -> "inf" / "-inf". The scenario readers of both languages then agree.
std::string formatNumber(double value);

/// "(a, b, …)", each entry by formatNumber: how a point or a vector reads in a message.
std::string formatVector(const Eigen::Ref<const Eigen::VectorXd>& v);

}  // namespace surfctl
